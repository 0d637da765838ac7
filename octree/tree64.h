// The 64-tree the traversal reads (octree/traversal.h): every level a 16-byte node of 4 x 4 x 4
// cells, the bottom level exactly the bricks (octree/octree.h), the levels above them derived
// from the 8-byte binary nodes by one kernel that both builders run (the host builder through a
// loop, the pipeline through its executor), so both give the same bytes.
//
// Levels: level m of the 64-tree has cells of edge 4^m leaves; level 0 is the bricks (cells =
// leaves), the root is level levels64(depth) - 1 and covers 4^levels64 leaves a side from the
// root's minimum corner. A level-m node (m >= 1) is the binary node of level depth - 2 - 2m (its
// 64 cells are its grandchildren); with an odd depth the top level's node is a virtual parent of
// the binary root, whose cells beyond 2^depth leaves are empty.
//
// A node is an OctreeBrick (its first_leaf is the first child): bit b of mask is the cell whose
// Morton code within the node is b (brick_bit, octree/traversal.h: the low 3 bits from bit 0 of the
// cell's three local coordinates, the high 3 bits from bit 1), and that cell's child is node
// first_child + popcount(mask & ((1 << b) - 1)) of the level below, which for level 1 indexes the
// bricks and for higher levels this array. The array `upper64` holds levels top-1 .. 1, root first,
// each level in Morton order (the order of the binary nodes it comes from); a tree of depth <= 2
// has no upper level (the root is brick 0).
#pragma once

#include <cstdint>
#include <vector>

#include "base/hostdev.h"
#include "octree/octree.h"

namespace oc {

// Levels of the 64-tree, bricks included: 1 for depth 0 .. 2, else ceil(depth / 2).
OC_HD OC_INLINE constexpr uint32_t levels64(uint32_t depth) {
  return depth <= 2 ? 1u : (depth + 1u) / 2u;
}

// One upper level to derive: its nodes come from `count` binary nodes starting at `bin_offset`
// (or, virtual_root, from the binary root's virtual parent: one node), are written at
// `out_offset` of upper64, and their first children, binary indices two levels down, become
// indices of the level below by `- child_sub + child_add`.
struct Upper64Level {
  uint32_t bin_offset = 0, count = 0, out_offset = 0;
  uint32_t child_sub = 0, child_add = 0;
  bool virtual_root = false;
};

// Node k of one upper level (host and device: the same arithmetic, the same bytes).
struct Upper64Kernel {
  const OctreeNode* nodes;  // the binary node array, all levels (same memory as out)
  Upper64Level level;
  OctreeBrick* out;  // upper64
  OC_HD void operator()(uint32_t k) const {
    uint32_t child_mask = 1u, first_child = 0u;  // the virtual root: the binary root in octant 0
    if (!level.virtual_root) {
      const OctreeNode n = nodes[level.bin_offset + k];
      child_mask = n.child_mask;
      first_child = n.first_child;
    }
    OctreeBrick node{0, 0, 0};
    uint32_t rank = 0;
    for (uint32_t c = 0; c < 8; ++c) {
      if (!(child_mask >> c & 1u)) continue;
      const OctreeNode child = nodes[first_child + rank++];
      node.mask |= uint64_t(child.child_mask) << (8u * c);  // cell bit g | c << 3
    }
    node.first_leaf = nodes[first_child].first_child - level.child_sub + level.child_add;
    out[level.out_offset + k] = node;
  }
};

// The upper levels' layout from the binary levels' offsets and counts (offset[l], count[l] for
// l < depth) and brick_base; total receives the node count of upper64.
std::vector<Upper64Level> upper64_levels(uint32_t depth, const std::vector<uint64_t>& offset,
                                         const std::vector<uint64_t>& count, uint32_t brick_base,
                                         uint32_t& total);

// Fills tree.upper64 from tree.nodes (build_bricks calls it).
void build_upper64(Octree& tree);

}  // namespace oc
