// A volume model: the active voxels of one float grid of an OpenVDB (.vdb) or NanoVDB (.nvdb)
// file, as loaded, in the file's own index and world frames (host memory). octree/build_grid.cpp
// turns it into leaves and a density a leaf.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "base/vec3.h"
#include "mesh/input_limits.h"

namespace oc {

struct DensityGrid {
  std::string name;         // the grid's name in the file
  double voxel_size = 1.0;  // edge of a voxel, file world units (uniform scale only)
  // File world position of the minimum corner of voxel (0, 0, 0): voxel (i, j, k) spans
  // corner + [i, i + 1] x [j, j + 1] x [k, k + 1] times voxel_size. (OpenVDB and NanoVDB put a
  // voxel's centre at index * voxel_size + translation, so corner = translation - voxel_size / 2.)
  Vec3d corner{};
  std::vector<std::array<int32_t, 3>> voxels;  // the active voxels, index coordinates
  std::vector<float> values;                   // their densities (finite, >= 0), as voxels
  // The file says its grid is already in octocloud's world frame (export-leaves writes it): it is
  // placed as --keep-units places a grid, with no centring or scaling.
  bool octocloud_frame = false;
};

// The frame marker export-leaves writes: a string metadata item of the grid in .vdb (key, value),
// one block of blind data named by the key and holding the value's bytes in .nvdb.
constexpr const char* kOctocloudFrameKey = "octocloud_frame";
constexpr const char* kOctocloudFrameValue = "world";

// What a loaded grid holds in memory, bytes (voxels and values).
inline uint64_t density_grid_bytes(uint64_t voxels) {
  return voxels * (sizeof(std::array<int32_t, 3>) + sizeof(float));
}

// Which grid of a file to read and how.
struct GridSelection {
  std::string name;  // the grid to read; empty: "density", else the only float grid
};

// The readers behind load_mesh for .vdb and .nvdb (mesh/grid_openvdb.cpp, mesh/grid_nanovdb.cpp).
// Throw oc::Error with one line naming the file: not readable, truncated or corrupt, no float
// grid, an unknown or ambiguous grid name (the message lists the grids), a grid of another value
// type, a transform other than uniform scale and translation, NaN, infinite or negative values,
// or more voxels than limits.max_mesh_bytes allows (refused before the voxels are read).
// Built without OpenVDB, load_openvdb throws saying so.
DensityGrid load_openvdb(const std::string& path, const ReadLimits& limits,
                         const GridSelection& select);
DensityGrid load_nanovdb(const std::string& path, const ReadLimits& limits,
                         const GridSelection& select);

namespace detail {
// The checks both readers share: `name` chosen from the float grids `floats` of a file whose
// grids are `all` (name: type pairs for the message). Returns the index into floats.
size_t choose_grid(const std::string& path, const std::vector<std::string>& floats,
                   const std::vector<std::pair<std::string, std::string>>& all,
                   const GridSelection& select);
// A 4x4 affine map (row-major, row vectors: world = index * M + translation, OpenVDB's
// convention; m[i][j] for i, j < 3 is the linear part) checked for uniform positive scale and
// no rotation or shear. Returns the voxel size; throws oc::Error naming the file otherwise.
double uniform_voxel_size(const std::string& path, const double linear[3][3]);
// Throws for a value that is NaN, infinite or negative (voxel index coordinates in the message).
void check_density_value(const std::string& path, const std::string& grid, float v, int32_t i,
                         int32_t j, int32_t k);
// Throws when `voxels` active voxels would not fit limits.max_mesh_bytes.
void check_grid_budget(const std::string& path, const std::string& grid, uint64_t voxels,
                       const ReadLimits& limits);
}  // namespace detail

}  // namespace oc
