// What the viewer keeps of a volume model's build between builds. Plain data, no GL.
#pragma once

#include <string>

#include "octree/build.h"
#include "octree/octree.h"

namespace oc {

// A volume model's build choices (BuildOptions' grid_name, density_cutoff, keep_units and
// interpolation): from the command line or the scene file, kept for every later build, File ->
// Open and the hand-off. A mesh's builds do not read them.
struct VolumeChoices {
  std::string grid_name;  // empty: 'density', else the only float grid
  double density_cutoff = 0.0;
  bool keep_units = false;
  Interpolation interpolation = Interpolation::Box;
};

// The choices of a build's options, and the options given the choices (the other fields kept).
inline VolumeChoices volume_choices(const BuildOptions& o) {
  return VolumeChoices{o.grid_name, o.density_cutoff, o.keep_units, o.interpolation};
}
inline void apply_volume_choices(const VolumeChoices& v, BuildOptions& o) {
  o.grid_name = v.grid_name;
  o.density_cutoff = v.density_cutoff;
  o.keep_units = v.keep_units;
  o.interpolation = v.interpolation;
}

}  // namespace oc
