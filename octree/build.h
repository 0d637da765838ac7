// Mesh -> sparse octree (docs/method.md, section 1). Host only.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "mesh/mesh.h"
#include "octree/octree.h"

namespace oc {

struct BuildOptions {
  double resolution = 0.02;  // leaf edge in normalised model units (largest side = 1)
  Fill fill = Fill::Shell;
  bool coverage = false;  // also build Octree::coverage (the physical medium's coverage density)
  double max_octree_mb = 4096;  // refuse before allocating when the estimate is larger
  // Which flag set that budget, for the refusal's message ("" : --max-octree-mb).
  std::string budget_note;
  // Optional: set to true from another thread to abandon the build (it then throws oc::Error).
  const std::atomic<bool>* cancel = nullptr;
  // Optional: called with the fraction done, 0..1, from the building thread.
  std::function<void(float)> progress;
};

// The mesh in the normalised world frame (double precision, host memory).
struct NormalizedMesh {
  std::vector<Vec3d> positions;
  const std::vector<std::array<uint32_t, 3>>* triangles = nullptr;
  Vec3d file_center{};
  double scale = 1.0;
};
NormalizedMesh normalize_mesh(const Mesh& mesh);

struct OctreeEstimate {
  uint32_t depth = 0;
  double root_size = 1.0;
  uint64_t leaves = 0;  // estimated leaf count
  uint64_t bytes = 0;   // estimated peak memory of the build and the finished octree
};

// Depth for a resolution (throws oc::Error for a resolution <= 0, NaN, infinite or too fine).
uint32_t depth_for_resolution(double resolution);
OctreeEstimate estimate_octree(const NormalizedMesh& mesh, const BuildOptions& options);

// Throws oc::Error for bad options, for an estimate over the budget (the message gives the
// estimated size and the finest resolution that fits, octree/resolution_budget.h), or when
// cancelled.
Octree build_octree(const Mesh& mesh, const BuildOptions& options);

// Exposed for tests: cell coordinates (at the leaf level) of every leaf a triangle overlaps,
// by brute force over all cells of its bounding box.
struct LeafGrid {
  Vec3d root_min;
  double resolution;
  uint32_t cells;  // per axis, 2^depth
  Vec3d cell_center(uint32_t x, uint32_t y, uint32_t z) const {
    return Vec3d(root_min.x + (x + 0.5) * resolution, root_min.y + (y + 0.5) * resolution,
                 root_min.z + (z + 0.5) * resolution);
  }
};
LeafGrid leaf_grid(const OctreeHeader& header);

// Morton codes of the cells whose centres lie inside the mesh, by ray parity along the three
// axes with a majority vote (robust to small holes in open meshes). Host memory.
std::vector<uint64_t> interior_cells(const NormalizedMesh& mesh, const LeafGrid& grid,
                                     const std::atomic<bool>* cancel);

}  // namespace oc
