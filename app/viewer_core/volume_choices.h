// What the viewer keeps of a volume model's build between builds. Plain data, no GL.
#pragma once

#include <string>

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

}  // namespace oc
