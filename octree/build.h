// Mesh -> sparse octree (docs/method.md, section 1). Host only.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "mesh/mesh.h"
#include "octree/coverage_votes.h"
#include "octree/octree.h"

namespace oc {

struct OctreeEstimate;

struct BuildOptions {
  double resolution = 0.02;  // leaf edge in normalised model units (largest side = 1)
  Fill fill = Fill::Shell;
  // Also fill Octree::coverage, the fraction of each leaf inside the solid (leaf_coverage below),
  // for the physical medium's coverage density.
  bool coverage = false;
  double max_octree_mb = 4096;  // refuse before allocating when the estimate is larger
  // A volume model (Mesh::grid, octree/build_grid.h): voxels with a value above density_cutoff
  // become leaves; resolution_from_grid builds at the grid's own voxel size (resolution is then
  // not read); keep_units places the grid in its file's world units (no centring or scaling).
  double density_cutoff = 0.0;
  bool resolution_from_grid = false;
  bool keep_units = false;
  Interpolation interpolation = Interpolation::Box;  // how the density varies inside a leaf
  std::string grid_name;  // which grid of the file (load_mesh's GridSelection); empty: the default
  // Which flag set that budget, for the refusal's message ("" : --max-octree-mb).
  std::string budget_note;
  // Optional: set to true from another thread to abandon the build (it then throws oc::Error).
  const std::atomic<bool>* cancel = nullptr;
  // Optional: called with the fraction done, 0..1, from the building thread.
  std::function<void(float)> progress;
  // Optional: called with the estimate (struct OctreeEstimate below) once it is within the
  // budget, before the build allocates anything (what `render` reports).
  std::function<void(const OctreeEstimate&)> on_estimate;
};

// The normalisation normalize_mesh applies (world = (file - center) * scale) and the mesh's box
// in file units, as doubles. Throws oc::Error for a zero or non-finite extent.
struct MeshFrame {
  Vec3d lo, hi;  // file units
  Vec3d center;
  double scale = 1.0;
};
MeshFrame mesh_frame(const Mesh& mesh);

// The mesh in the normalised world frame (double precision, host memory), with the frame that
// normalised it.
struct NormalizedMesh {
  std::vector<Vec3d> positions;
  const std::vector<std::array<uint32_t, 3>>* triangles = nullptr;
  MeshFrame frame;
};
NormalizedMesh normalize_mesh(const Mesh& mesh);

// The box of the mesh of frame f in cell units of the octree of header h, each cell cut into k
// along every axis (k = 1: leaf cells; x is (((file x - center) * scale) - root_min) / r * k, the
// operations that give the vertices in cell units). Not clamped to the root.
void mesh_box_in_cells(const MeshFrame& f, const OctreeHeader& h, double k, Vec3d& lo, Vec3d& hi);

// The header's leaf box (OctreeHeader::leaf_box, the traversal's clip) for a mesh of frame f in
// the octree of header h: the closed cells that touch the mesh's box, by the rule the voxeliser
// applies to each triangle's box (so it holds every shell cell, and the solid fill's interior,
// which lies inside the shell), clamped to the root. The mesh's box is computed by the same
// operations as the vertices in cell units, so it is exact, and the clip is the leaves' own box
// or one cell wider where an extreme vertex lies on a cell plane. Both builders call it with the
// same frame and header, so their octrees stay identical.
CellBox leaf_clip_box(const MeshFrame& f, const OctreeHeader& h);

struct OctreeEstimate {
  uint32_t depth = 0;
  double root_size = 1.0;
  uint64_t leaves = 0;  // estimated leaf count
  uint64_t bytes = 0;   // estimated peak memory of the build and the finished octree
};

// Depth for a resolution (throws oc::Error for a resolution <= 0, NaN, infinite or too fine).
uint32_t depth_for_resolution(double resolution);
OctreeEstimate estimate_octree(const NormalizedMesh& mesh, const BuildOptions& options);

// The header of the octree build_octree makes for these options, before its leaves are known:
// depth, resolution, root box (node and leaf counts 0). Throws oc::Error for a bad resolution.
OctreeHeader octree_header_for(const BuildOptions& options);

// Throws oc::Error for a budget <= 0, or when the estimate is over the budget (the message gives
// the estimated size and the finest resolution that fits, octree/resolution_budget.h).
void check_octree_budget(const NormalizedMesh& mesh, const BuildOptions& options);

// Throws oc::Error for bad options, for an estimate over the budget (the message gives the
// estimated size and the finest resolution that fits, octree/resolution_budget.h), or when
// cancelled. A volume model (mesh.grid) is built by build_octree_from_grid (octree/build_grid.h).
Octree build_octree(const Mesh& mesh, const BuildOptions& options);

namespace detail {
// Both builders' (octree/build.cpp, octree/build_grid.cpp): "12.34 MiB" (two decimals under
// 10 MiB) for budget messages, and the throw of a build whose cancel flag is set.
std::string format_mib(double bytes);
void throw_if_cancelled(const std::atomic<bool>* cancel);
}  // namespace detail

// The node levels of tree (header.depth set) from its leaves' Morton codes, sorted and unique:
// fills tree.nodes, tree.leaf_codes, header.node_count and header.leaf_count (both builders).
void build_levels(Octree& tree, std::vector<uint64_t>&& codes);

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

// Coverage of each leaf (leaf_codes[i], Morton codes of leaf cells, any set of cells), the rule a
// GPU builder must follow to match it byte for byte:
//  - Samples: leaf cell (x, y, z) (cell units: it spans [x, x + 1] relative to the root's minimum
//    corner, leaf_grid) has 64 samples at (x + (a + 0.5) / 4, y + (b + 0.5) / 4, z + (c + 0.5) / 4)
//    for a, b, c in 0..3, i.e. sample (4x + a, ...) + 0.5 of the lattice subdivided 4 times;
//    vertices go to that lattice as ((p - root_min) * (1 / resolution)) * 4 in doubles.
//  - Inside: the solid fill's rule on that lattice (octree/column_parity.h): along each axis the
//    column through the sample, its crossings with the triangles by the top-left rule on the
//    projection and barycentric depth; inside by that axis when strictly between crossings 2m and
//    2m + 1 of the sorted list; a column with an odd crossing count abstains; inside when
//    2 * (inside votes) > (non-abstaining axes) > 0.
//  - Value: count = inside samples (0..64), q = floor((255 * count + 32) / 64) (round half up:
//    count 32 gives 128), so q / 255 is the fraction of the leaf inside the solid.
// Host memory; throws oc::Error when cancelled; progress gets the fraction done, 0..1.
std::vector<uint8_t> leaf_coverage(const NormalizedMesh& mesh, const LeafGrid& grid,
                                   const std::vector<uint64_t>& leaf_codes,
                                   const std::atomic<bool>* cancel,
                                   const std::function<void(float)>& progress);

}  // namespace oc
