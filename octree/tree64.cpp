// The upper levels of the 64-tree (octree/tree64.h) on the host.
#include "octree/tree64.h"

#include <stdexcept>

namespace oc {

std::vector<Upper64Level> upper64_levels(uint32_t depth, const std::vector<uint64_t>& offset,
                                         const std::vector<uint64_t>& count, uint32_t brick_base,
                                         uint32_t& total) {
  std::vector<Upper64Level> out;
  total = 0;
  const uint32_t levels = levels64(depth);
  if (levels < 2) return out;
  // Level m (top-1 .. 1) comes from binary level depth - 2 - 2m (-1: the virtual root).
  std::vector<uint32_t> out_offset(levels, 0);
  for (uint32_t m = levels - 1; m >= 1; --m) {
    const int b = int(depth) - 2 - 2 * int(m);
    Upper64Level L;
    L.virtual_root = b < 0;
    L.bin_offset = L.virtual_root ? 0u : uint32_t(offset[size_t(b)]);
    L.count = L.virtual_root ? 1u : uint32_t(count[size_t(b)]);
    L.out_offset = total;
    out_offset[m] = total;
    total += L.count;
    out.push_back(L);
  }
  // Children two binary levels down: bricks for level 1, else the next upper level.
  for (Upper64Level& L : out) {
    const uint32_t m = levels - 1 - uint32_t(&L - out.data());
    const int b2 = int(depth) - 2 * int(m);  // binary level of the grandchildren
    if (m == 1) {
      L.child_sub = brick_base;
      L.child_add = 0;
    } else {
      L.child_sub = uint32_t(offset[size_t(b2)]);
      L.child_add = out_offset[m - 1];
    }
  }
  return out;
}

void build_upper64(Octree& tree) {
  tree.upper64.clear();
  const uint32_t depth = tree.header.depth;
  if (levels64(depth) < 2) return;
  // The binary levels' offsets: level l + 1 starts at the first child of level l's first node.
  std::vector<uint64_t> offset(depth, 0), count(depth, 0);
  for (uint32_t l = 0; l + 1 < depth; ++l) offset[l + 1] = tree.nodes[offset[l]].first_child;
  for (uint32_t l = 0; l < depth; ++l)
    count[l] = (l + 1 < depth ? offset[l + 1] : tree.nodes.size()) - offset[l];
  if (offset[depth - 2] != tree.brick_base)
    throw std::logic_error("build_upper64: the bricks are not the nodes of level depth-2");
  uint32_t total = 0;
  const std::vector<Upper64Level> levels =
      upper64_levels(depth, offset, count, tree.brick_base, total);
  tree.upper64.assign(total, OctreeBrick{0, 0, 0});
  for (const Upper64Level& L : levels) {
    const Upper64Kernel k{tree.nodes.data(), L, tree.upper64.data()};
    for (uint32_t i = 0; i < L.count; ++i) k(i);
  }
}

}  // namespace oc
