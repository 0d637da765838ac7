// export-leaves to volume files: the octree's leaves as a float grid named "density" in an
// OpenVDB (.vdb) or NanoVDB (.nvdb) file, one voxel a leaf, in octocloud's world frame: voxel
// (i, j, k) is leaf cell (i, j, k), so the voxel size is the leaf edge and a voxel's centre lies at
// index * resolution + root_min + resolution / 2 (world units). The grid carries the frame marker
// (mesh/density_grid.h: grid metadata in .vdb, blind data in .nvdb), so --model reads it back in
// that frame (no centring or scaling) and gives the same octree (octree/build_grid.h). Host only.
#pragma once

#include <string>
#include <vector>

#include "octree/octree.h"

namespace oc {

// The value each leaf carries: 1, its coverage (coverage / 255, built with the octree), or a
// volume model's own density.
enum class ExportDensity { One, Coverage };
std::vector<float> export_values(const Octree& tree, ExportDensity mode);

// Write the leaves with `values` (one a leaf, leaf order) through an atomic file. Throw oc::Error
// (a build without OpenVDB refuses .vdb, naming the package).
void write_leaves_openvdb(const std::string& path, const Octree& tree,
                          const std::vector<float>& values);
void write_leaves_nanovdb(const std::string& path, const Octree& tree,
                          const std::vector<float>& values);

}  // namespace oc
