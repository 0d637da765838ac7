// The bricks of 4 x 4 x 4 leaves the traversal steps through (octree/octree.h).
#include <stdexcept>

#include "octree/octree.h"
#include "octree/tree64.h"

namespace oc {

void build_bricks(Octree& tree) {
  tree.bricks.clear();
  const uint32_t depth = tree.header.depth;
  // Nodes of levels 0 .. depth-3 come first; count them from the leaf codes (a level's nodes are
  // the distinct codes >> 3 of the level below).
  tree.brick_base = 0;
  if (depth >= 2) {
    for (uint32_t l = 0; l + 2 < depth; ++l) {
      const uint32_t shift = 3 * (depth - l);
      uint64_t last = ~0ull;
      for (uint64_t c : tree.leaf_codes)
        if ((c >> shift) != last) {
          last = c >> shift;
          ++tree.brick_base;
        }
    }
  }
  uint64_t last = ~0ull;
  for (size_t i = 0; i < tree.leaf_codes.size(); ++i) {
    const uint64_t c = tree.leaf_codes[i];
    const uint64_t brick = depth >= 2 ? c >> 6 : 0;
    if (i == 0 || brick != last) tree.bricks.push_back(OctreeBrick{0, uint32_t(i), 0});
    last = brick;
    tree.bricks.back().mask |= 1ull << (c & 63);
  }
  if (depth >= 2 && size_t(tree.brick_base) + tree.bricks.size() > tree.nodes.size())
    throw std::logic_error("build_bricks: the bricks are not the nodes of level depth-2");
  build_upper64(tree);
}

}  // namespace oc
