// The sparse octree: one flat, pointer-less node array (8 bytes a node), children of a node
// contiguous, only non-empty nodes stored, every leaf exactly `resolution` wide.
//
// Coordinates: "world" is the normalised model frame (largest bounding-box side 1, box centred
// at the origin), the frame of cameras, scenes and export-leaves. The root cube is
// [root_min, root_min + root_size]^3 with root_size = resolution * 2^depth.
//
// Layout: nodes are stored level by level (root first), each level in Morton order. A node at
// level < depth-1 lists its children as nodes: child i (bit i of child_mask) is
// nodes[first_child + popcount(child_mask & ((1 << i) - 1))]. A node at level depth-1 lists
// leaves the same way, but first_child indexes the leaf numbering (0 .. leaf_count-1, Morton
// order), not the node array. Leaves carry no node: every stored leaf has data. Depth 0 means
// the root itself is the one leaf (leaf 0) and there are no nodes.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/enum_names.h"
#include "base/hostdev.h"
#include "base/vec3.h"

namespace oc {

struct OctreeNode {
  uint32_t first_child;  // index of the first child node, or of the first leaf at depth-1
  uint8_t child_mask;    // bit i: child i (x | y << 1 | z << 2) exists
  uint8_t reserved[3];
};
static_assert(sizeof(OctreeNode) == 8, "an octree node is 8 bytes");

// The two bottom levels as bricks of 4 x 4 x 4 leaves (the traversal's layout, octree/traversal.h):
// brick i is the node at level depth-2 of index brick_base + i in the node array; bit b of mask
// is the leaf whose Morton code within the brick is b (x | y << 1 | z << 2 of the low bits, then
// the same of the high bits), and that leaf's index is first_leaf + popcount(mask & ((1 << b) -
// 1)). A tree of depth 0 or 1 has one brick, the root (its leaves in the low 1 or 8 bits).
struct alignas(16) OctreeBrick {
  uint64_t mask;
  uint32_t first_leaf;
  uint32_t reserved;
};
static_assert(sizeof(OctreeBrick) == 16, "a brick is 16 bytes");

enum class Fill { Shell, Solid };
constexpr EnumName<Fill> kFillNames[] = {{Fill::Shell, "shell"}, {Fill::Solid, "solid"}};

// How a volume model's density varies inside the octree (octree/build_grid.h): box, constant in
// each leaf (a leaf is a voxel, or the box filter of voxels); linear, the trilinear blend of the
// values at voxel centres, as OpenVDB's, NanoVDB's and Cycles' samplers read a grid (each leaf is
// then the cell between 8 voxel centres, with its 8 corner values).
enum class Interpolation { Box, Linear };
constexpr EnumName<Interpolation> kInterpolationNames[] = {{Interpolation::Box, "box"},
                                                           {Interpolation::Linear, "linear"}};

// A box of leaf cells, [lo, hi) per axis (leaf units from the root's minimum corner).
struct CellBox {
  uint32_t lo[3] = {0, 0, 0};
  uint32_t hi[3] = {0, 0, 0};
};

// Plain-old-data description shared by host and device.
struct OctreeHeader {
  Vec3d root_min{};         // world units
  double root_size = 1.0;   // world units, = resolution * 2^depth
  double resolution = 1.0;  // leaf edge, world units
  uint32_t depth = 0;
  uint32_t node_count = 0;
  uint32_t leaf_count = 0;
  // Every leaf lies in these cells (the builders' leaf_clip_box: the cells the mesh's box
  // touches, by the voxeliser's rule). The traversal clips rays to it instead of the root cube
  // (octree/traversal.h). All zero: no box, the root.
  CellBox leaf_box{};
};

// What the traversal reads: the header plus pointers to its arrays, which live in host memory for
// the CPU backend and in device memory for the CUDA backend. The traversal (octree/traversal.h)
// reads the 64-tree: upper64 and the bricks (octree/tree64.h). The binary traversal kept for
// comparison (octree/traversal_binary.h) reads the binary nodes of levels 0 .. depth-3 (the first
// brick_base nodes) and the bricks; the renderers leave `nodes` null.
struct OctreeView {
  OctreeHeader header;
  const OctreeNode* nodes = nullptr;
  const OctreeBrick* bricks = nullptr;
  uint32_t brick_base = 0;               // node index of brick 0 (the first node at level depth-2)
  const OctreeBrick* upper64 = nullptr;  // the 64-tree's levels above the bricks
};

// A built octree's arrays by pointer, in one memory (host, or device where the GPU build left
// them: octree/cuda/octree_build_cuda.h); the owner keeps them alive. What a renderer copies
// within its own memory, and what the stats read (the header and the counts).
struct OctreeArrays {
  OctreeHeader header;
  Fill fill = Fill::Shell;
  uint32_t brick_base = 0, brick_count = 0;
  Vec3d file_center{};
  double scale = 1.0;
  const OctreeNode* nodes = nullptr;     // header.node_count
  const OctreeBrick* bricks = nullptr;   // brick_count
  const OctreeBrick* upper64 = nullptr;  // upper64_count (octree/tree64.h)
  uint32_t upper64_count = 0;
  const uint64_t* leaf_codes = nullptr;  // header.leaf_count
  const uint8_t* coverage = nullptr;     // header.leaf_count, or null when not built
  const float* density = nullptr;        // header.leaf_count, or null (a mesh's octree)
  uint64_t peak_bytes = 0;               // the build's peak memory (budget accounting)
};

// Host-side octree with what the builder knows besides the nodes.
struct Octree {
  OctreeHeader header;
  Fill fill = Fill::Shell;
  std::vector<OctreeNode> nodes;     // host memory, uploaded to the device in one copy
  std::vector<uint64_t> leaf_codes;  // Morton code of each leaf (leaf i), cell coordinates
  std::vector<OctreeBrick> bricks;   // from nodes and leaf codes by build_bricks()
  std::vector<OctreeBrick> upper64;  // the 64-tree above the bricks (octree/tree64.h)
  // Fraction of leaf i inside the mesh's solid, coverage[i] / 255 (leaf order, as leaf_codes),
  // from 4 x 4 x 4 sub-cell inside tests (oc::leaf_coverage, octree/build.h, states the exact
  // rule). Host memory, its own array beside the 8-byte nodes (which stay as they are); empty
  // unless BuildOptions::coverage asked for it. Not counted in bytes(): see coverage_bytes().
  std::vector<uint8_t> coverage;
  // A volume model's density of leaf i (leaf order, as leaf_codes): the grid's values averaged
  // over the leaf's volume (octree/build_grid.h). The physical medium's extinction is sigma_t
  // times it, the opacity model's alpha becomes 1 - (1 - alpha)^density. Host memory beside the
  // nodes; empty for a mesh's octree. Not counted in bytes(): see density_bytes().
  std::vector<float> density;
  // With Interpolation::Linear, the density at the 8 corners of leaf i: density_corners[8 i + c],
  // corner c = x + 2 y + 4 z (1: the leaf's maximum side on that axis); density[i] is then their
  // mean, the trilinear field's average over the leaf. Empty otherwise. Host memory.
  std::vector<float> density_corners;
  uint32_t brick_base = 0;
  double build_seconds = 0.0;
  // Normalisation applied to the mesh: world = (file - file_center) * scale.
  Vec3d file_center{};
  double scale = 1.0;
  // The same arrays in device memory where the GPU build left them (its owner kept alive through
  // this pointer), or null: a CUDA renderer copies them within the device instead of uploading.
  std::shared_ptr<const OctreeArrays> device;

  OctreeView view() const {
    return OctreeView{header, nodes.data(), bricks.data(), brick_base, upper64.data()};
  }
  size_t bytes() const { return nodes.size() * sizeof(OctreeNode); }           // the node array
  size_t coverage_bytes() const { return coverage.size() * sizeof(uint8_t); }  // 0 when not built
  size_t density_bytes() const {                                               // 0: a mesh's
    return (density.size() + density_corners.size()) * sizeof(float);
  }
  // What the traversal reads (and the renderers upload): the 64-tree, upper levels and bricks.
  size_t traversal_bytes() const { return (upper64.size() + bricks.size()) * sizeof(OctreeBrick); }
  // World-space box of leaf i.
  void leaf_box(uint32_t leaf, Vec3d& lo, Vec3d& hi) const;
  // The box of all leaf cells (an empty box, lo = hi = 0, when there are none).
  CellBox leaf_cells_box() const;
};

// Fills tree.bricks and tree.brick_base from tree.leaf_codes and tree.header, then tree.upper64
// from tree.nodes (build_octree calls it).
void build_bricks(Octree& tree);

const char* fill_name(Fill f);
Fill parse_fill(const std::string& s);  // "shell" | "solid", throws oc::Error otherwise

}  // namespace oc
