// The binary traversal: octree/traversal.h's previous loop over the 8-byte binary nodes (a
// descent per binary level, a stack of node indices, three per-axis copies of the step), kept
// beside the 64-tree traversal for the benchmark's before-and-after (bench/oc_trav_bench.cu) and
// for the tests that prove both visit the same leaves with the same parameters. Same
// conventions, same exactness bound (octree/traversal.h); it reads OctreeView::nodes (levels
// 0 .. depth-3) and the bricks.
#pragma once

#include "octree/traversal.h"

namespace oc {

// Visits, front to back, every leaf whose open segment overlaps [tmin, tmax) (world t), as
// traverse() does, through the binary nodes.
template <class RayType, class Visitor, bool OutlineSetup = true, bool ClipToLeafBox = true>
OC_HD inline TraversalResult traverse_binary(const OctreeView& tree, const RayType& ray, float tmin,
                                             float tmax, Visitor& visit) {
  TraversalResult res{true, 0};
  const OctreeHeader& h = tree.header;
  const uint32_t depth = h.depth;
  const RaySetup su = OutlineSetup ? setup_ray_outlined<RayType, ClipToLeafBox>(h, ray, tmin, tmax)
                                   : setup_ray<RayType, ClipToLeafBox>(h, ray, tmin, tmax);
  if (!su.hit) return res;
  uint32_t cell[3] = {su.cell[0], su.cell[1], su.cell[2]};
  const float of[3] = {su.of[0], su.of[1], su.of[2]};
  const float inv[3] = {su.inv[0], su.inv[1], su.inv[2]};
  const int32_t step[3] = {su.step[0], su.step[1], su.step[2]};
  const float t_end_f = su.t_end, t_start_f = su.t_start, to_world_f = su.to_world;
  auto world_t = [&](float t) { return mul_rn(add_rn(t, t_start_f), to_world_f); };
  auto tplane = [&](int k, uint32_t p) { return mul_rn(sub_rn(float(p), of[k]), inv[k]); };

  // ---- descent to the deepest node containing the start point ------------------------------
  const uint32_t brick_level = depth >= 2 ? depth - 2 : 0;
  uint32_t stack[kMaxOctreeDepth];
  uint32_t level = 0, node = 0;
  OctreeNode nd{0, 0, {0, 0, 0}};
  OctreeBrick br{0, 0, 0};
  if (brick_level == 0)
    br = load_brick(tree.bricks);
  else
    nd = load_node(tree.nodes);
  uint32_t sh = 0;  // log2 of the current cell's edge, leaves
  for (;;) {
    if (level == brick_level) {
      sh = 0;
      break;
    }
    sh = depth - level - 1;
    const uint32_t bit =
        (cell[0] >> sh & 1u) | (cell[1] >> sh & 1u) << 1 | (cell[2] >> sh & 1u) << 2;
    if (!(nd.child_mask >> bit & 1u)) break;
    const uint32_t index = nd.first_child + popcount_mask8(nd.child_mask & ((1u << bit) - 1u));
    stack[level++] = node;
    if (level == brick_level) {
      node = index - tree.brick_base;
      br = load_brick(tree.bricks + node);
    } else {
      node = index;
      nd = load_node(tree.nodes + index);
    }
  }
  uint32_t cur[3];
  float tx[3];
  for (int k = 0; k < 3; ++k) {
    cur[k] = cell[k] >> sh << sh;
    tx[k] = step[k] == 0 ? oc_inf() : tplane(k, cur[k] + (step[k] > 0 ? 1u << sh : 0u));
  }
  float t_cur = 0.0f;

  // ---- one loop: visit or descend, else step (ascending out of finished nodes) -------------
  for (;;) {
    ++res.steps;
    const float t_out = min_nn(tx[0], min_nn(tx[1], tx[2]));
    if (t_out > t_cur) {
      if (level == brick_level) {
        const uint32_t bit = brick_bit(cur[0], cur[1], cur[2]);
        if (br.mask >> bit & 1ull) {
          const uint32_t leaf = br.first_leaf + popcount64(br.mask & ((1ull << bit) - 1ull));
          if (!visit(leaf, world_t(t_cur), world_t(min_nn(t_out, t_end_f)), cur)) {
            res.completed = false;
            return res;
          }
        }
      } else {
        const uint32_t bit =
            (cur[0] >> sh & 1u) | (cur[1] >> sh & 1u) << 1 | (cur[2] >> sh & 1u) << 2;
        if (nd.child_mask >> bit & 1u) {  // descend into the cell's node
          const uint32_t index =
              nd.first_child + popcount_mask8(nd.child_mask & ((1u << bit) - 1u));
          stack[level++] = node;
          const uint32_t size = 1u << sh;  // the cell's edge, which the child node covers
          uint32_t sub;                    // log2 of the child cells' edge
          if (level == brick_level) {
            node = index - tree.brick_base;
            br = load_brick(tree.bricks + node);
            sub = 0;
          } else {
            node = index;
            nd = load_node(tree.nodes + index);
            sub = sh - 1;
          }
          for (int k = 0; k < 3; ++k) {
            if (step[k] == 0) {
              cur[k] = cell[k] >> sub << sub;
              continue;
            }
            const uint32_t b = cur[k];
            // Sub-cells of edge 2^sub in [b, b + size): count the inner planes already crossed.
            uint32_t j;
            if (size >> sub == 2u) {
              j = (tplane(k, b + (1u << sub)) <= t_cur) ? 1u : 0u;
              if (step[k] < 0) j = 1u - j;
            } else {  // a brick: 4 leaves along the axis, planes b+1, b+2, b+3
              const bool c2 = tplane(k, b + 2u) <= t_cur;
              uint32_t crossed;
              if (c2)
                crossed = 2u + (tplane(k, step[k] > 0 ? b + 3u : b + 1u) <= t_cur ? 1u : 0u);
              else
                crossed = tplane(k, step[k] > 0 ? b + 1u : b + 3u) <= t_cur ? 1u : 0u;
              j = step[k] > 0 ? crossed : 3u - crossed;
            }
            cur[k] = b + (j << sub);
            tx[k] = tplane(k, cur[k] + (step[k] > 0 ? 1u << sub : 0u));
          }
          sh = sub;
          continue;
        }
      }
    }
    // Step to the next cell across the nearest exit plane. The axis is a compile-time index in
    // each branch, so the state stays in registers on the GPU (no dynamically indexed arrays).
    if (t_out >= t_end_f) return res;
    t_cur = t_out;
    auto advance = [&](auto axis) -> bool {  // false: the ray left the root
      constexpr int K = decltype(axis)::value;
      uint32_t node_mask = level == brick_level ? ~3u : ~((2u << sh) - 1u);  // cells of this node
      uint32_t next = cur[K] + uint32_t(step[K]) * (1u << sh);
      if (((next ^ cur[K]) & node_mask) == 0u) {
        cur[K] = next;
        tx[K] = tplane(K, next + (step[K] > 0 ? 1u << sh : 0u));
        return true;
      }
      // Left the node: up until the step stays inside an ancestor.
      for (;;) {
        if (level == 0) return false;
        node = stack[--level];
        nd = load_node(tree.nodes + node);
        sh = depth - level - 1;
        for (int a = 0; a < 3; ++a) cur[a] = cur[a] >> sh << sh;
        node_mask = ~((2u << sh) - 1u);
        next = cur[K] + uint32_t(step[K]) * (1u << sh);
        if (((next ^ cur[K]) & node_mask) == 0u) break;
      }
      cur[K] = next;
      for (int a = 0; a < 3; ++a)
        if (step[a] != 0) tx[a] = tplane(a, cur[a] + (step[a] > 0 ? 1u << sh : 0u));
      return true;
    };
    bool inside;
    if (tx[0] <= tx[1] && tx[0] <= tx[2])
      inside = advance(AxisIndex<0>{});
    else if (tx[1] <= tx[2])
      inside = advance(AxisIndex<1>{});
    else
      inside = advance(AxisIndex<2>{});
    if (!inside) return res;
  }
}

}  // namespace oc
