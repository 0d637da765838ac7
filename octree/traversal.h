// Octree traversal: a parametric (Revelles-style) descent through the 8-byte nodes to bricks of
// 4 x 4 x 4 leaves (a 64-bit occupancy mask, octree/octree.h), one digital differential
// analyser per level stepping on integer cell coordinates, a short stack of node indices.
// Reference: J. Revelles, C. Urena, M. Lastra, "An Efficient Parametric Algorithm for Octree
// Traversal", Journal of WSCG 8(2), 212-219, WSCG 2000, Plzen, ISBN 80-7082-612-6,
// http://wscg.zcu.cz/wscg2000/Papers_2000/X31.pdf (docs/method.md, reference [1]).
//
// Conventions (docs/method.md, section 2, for the first traversal, octree/traversal_revelles.h;
// this one as follows):
// - The ray is p + t d in world units (float or double, RayD); t is in units of |d|.
// - Planes: plane k of an axis lies at root_min + k * resolution, exactly (the doubles' real
//   values). Along an axis the ray is parallel to (component +0 or -0), the cell is decided
//   exactly from the double origin: a coordinate on a plane belongs to the cell above
//   (half-open cells). An origin inside the root starts in the cell it lies in, decided exactly
//   (on a plane: the cell the ray enters, below when the component is negative).
// - Everywhere else a plane's parameter is t = (P - O) * (1 / d) in float, leaf units, from the
//   plane's integer index P and the start point O (rounded once to float): one formula per plane,
//   so every level sees the same value and the traversal is the exact merge of three monotone
//   sequences of crossing parameters, each perturbed by at most E / |d_k| (E below). A leaf is
//   skipped, added or reordered against exact arithmetic only where two crossings on different
//   axes (or a crossing and the interval's start or end) lie within E / |d_a| + E / |d_b| of each
//   other: the ray passes within 2 E leaves, measured along an axis, of the edge where the two
//   planes meet. E = 4.000001 * 2^(depth - 24) + 2^-50 * (|origin| + 2^depth) leaves (proof in
//   bench/results/traversal-notes.md); an axis with |d_k| < 2^-100 max|d| is stepped as parallel,
//   adding its whole drift, < 2^(depth - 99) leaves, to the bound.
// - A leaf is reported with its entry and exit t clipped to [tmin, tmax]; cells the ray only
//   touches (zero-length segment: an edge or a corner) are not reported.
// - Termination does not depend on floating-point values: every step moves one integer cell
//   coordinate one cell forward in the ray's direction, every descent goes one level down.
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "base/exact_math.h"
#include "base/hostdev.h"
#include "base/ray.h"
#include "base/vec3.h"
#include "octree/morton.h"
#include "octree/octree.h"

namespace oc {

OC_HD OC_INLINE uint32_t popcount64(uint64_t x) {
#if OC_ON_DEVICE
  return __popcll(x);
#elif defined(__POPCNT__)
  return uint32_t(__builtin_popcountll(x));
#else  // without -mpopcnt the builtin is a library call; this is a dozen inline operations
  x = x - ((x >> 1) & 0x5555555555555555ull);
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0full;
  return uint32_t((x * 0x0101010101010101ull) >> 56);
#endif
}

// Bits set in a child mask (8 bits), inline on the host too.
OC_HD OC_INLINE uint32_t popcount_mask8(uint32_t x) {
#if OC_ON_DEVICE
  return __popc(x);
#elif defined(__POPCNT__)
  return uint32_t(__builtin_popcount(x));
#else
  x = x - ((x >> 1) & 0x55u);
  x = (x & 0x33u) + ((x >> 2) & 0x33u);
  return (x + (x >> 4)) & 0x0fu;
#endif
}

// Minimum of two floats that are never NaN (the traversal's parameters): one instruction on both
// sides (the host's fminf, with its NaN rules, is a library call without -ffast-math).
OC_HD OC_INLINE float min_nn(float a, float b) {
#if OC_ON_DEVICE
  return fminf(a, b);
#else
  return b < a ? b : a;
#endif
}

OC_HD OC_INLINE bool finite_d(double x) {
  return x - x == 0.0;
}

// ---- exact plane predicates (error-free transformations, no extended precision) ------------

// s + e == a + b exactly (Knuth's TwoSum; round to nearest, no overflow).
OC_HD OC_INLINE void two_sum(double a, double b, double& s, double& e) {
  s = dadd_rn(a, b);
  const double bv = dsub_rn(s, a);
  const double av = dsub_rn(s, bv);
  e = dadd_rn(dsub_rn(a, av), dsub_rn(b, bv));
}

// Sign of x - (m + p * r), exactly, for doubles x, m, r and an integer p (|p| < 2^53): the
// product split by a fused multiply-add, then Shewchuk's grow-expansion of the four terms
// (nonoverlapping, increasing magnitude: the sign is that of the largest nonzero term).
OC_HD inline int plane_side(double x, double m, double p, double r) {
  const double ph = dmul_rn(p, r);
  const double pl = fma(p, r, -ph);
  // Grow the expansion {x} by -m, -ph, -pl (fixed trip counts: registers, no local memory).
  double e0 = x, e1, e2, e3, q;
  two_sum(-m, e0, q, e0);
  e1 = q;
  two_sum(-ph, e0, q, e0);
  two_sum(q, e1, q, e1);
  e2 = q;
  two_sum(-pl, e0, q, e0);
  two_sum(q, e1, q, e1);
  two_sum(q, e2, q, e2);
  e3 = q;
  if (e3 != 0.0) return e3 > 0.0 ? 1 : -1;
  if (e2 != 0.0) return e2 > 0.0 ? 1 : -1;
  if (e1 != 0.0) return e1 > 0.0 ? 1 : -1;
  if (e0 != 0.0) return e0 > 0.0 ? 1 : -1;
  return 0;
}

// The cell c with m + c r <= x < m + (c + 1) r, exactly; with tie_down, a point exactly on plane
// c belongs to cell c - 1. approx is (x - m) / r or any value within a few cells; the result is
// clamped to [lo, hi] (both outside the grid when used to reject).
OC_HD inline double exact_cell(double x, double m, double r, double approx, bool tie_down,
                               double lo, double hi) {
  double c = floor(approx);
  // Filter: approx = fl(fl(x - m) * fl(1 / r)) is within 3 * 2^-53 |approx| of (x - m) / r, so a
  // value that far from both neighbouring integers has its floor decided (not on a plane).
  const double margin = 4.440892098500626e-16 /* 2^-51 */ * fabs(approx);
  if (c >= lo && c <= hi && approx - c > margin && c + 1.0 - approx > margin) return c;
  if (!(c >= lo)) c = lo;
  if (c > hi) c = hi;
  for (int it = 0; it < 4 && c > lo && plane_side(x, m, c, r) < 0; ++it) c -= 1.0;
  for (int it = 0; it < 4 && c < hi && plane_side(x, m, c + 1.0, r) >= 0; ++it) c += 1.0;
  if (tie_down && c > lo && plane_side(x, m, c, r) == 0) c -= 1.0;
  return c;
}

// Exponent e of a positive normal double x = m * 2^e, m in [1, 2); 2^e for |e| <= 1022.
OC_HD OC_INLINE int exponent_of(double x) {
#if OC_ON_DEVICE
  return int((__double_as_longlong(x) >> 52) & 0x7ff) - 1023;
#else
  uint64_t b;
  __builtin_memcpy(&b, &x, 8);
  return int((b >> 52) & 0x7ff) - 1023;
#endif
}
OC_HD OC_INLINE double pow2(int e) {
  const uint64_t b = uint64_t(e + 1023) << 52;
#if OC_ON_DEVICE
  return __longlong_as_double((long long)b);
#else
  double x;
  __builtin_memcpy(&x, &b, 8);
  return x;
#endif
}

struct TraversalResult {
  bool completed;  // false when the visitor stopped the traversal
  uint32_t steps;  // loop iterations, for throughput figures
};

template <int K>
struct AxisIndex {
  static constexpr int value = K;
};

OC_HD OC_INLINE OctreeNode load_node(const OctreeNode* p) {
#if OC_ON_DEVICE
  const uint2 v = __ldg(reinterpret_cast<const uint2*>(p));
  OctreeNode n;
  n.first_child = v.x;
  n.child_mask = uint8_t(v.y & 0xffu);
  n.reserved[0] = n.reserved[1] = n.reserved[2] = 0;
  return n;
#else
  return *p;
#endif
}

OC_HD OC_INLINE OctreeBrick load_brick(const OctreeBrick* p) {
#if OC_ON_DEVICE
  const uint4 v = __ldg(reinterpret_cast<const uint4*>(p));
  OctreeBrick b;
  b.mask = uint64_t(v.x) | uint64_t(v.y) << 32;
  b.first_leaf = v.z;
  b.reserved = 0;
  return b;
#else
  return *p;
#endif
}

// The 6-bit Morton index of a leaf inside its brick from its cell coordinates.
OC_HD OC_INLINE uint32_t brick_bit(uint32_t x, uint32_t y, uint32_t z) {
  return (x & 1u) | (y & 1u) << 1 | (z & 1u) << 2 | (x & 2u) << 2 | (y & 2u) << 3 | (z & 2u) << 4;
}

// What the loop needs from the set-up (double arithmetic, exact cells); kept out of line on the
// GPU so its double temporaries do not add to the register pressure of the kernels that inline
// several traversals (the path tracer: primary, shadow and bounce rays).
struct RaySetup {
  float of[3];       // start point, leaf units (float)
  float inv[3];      // 1 / d, local units (0 on parallel axes)
  uint32_t cell[3];  // the start cell (parallel axes: the ray's cell for good)
  int32_t step[3];   // +1, -1, or 0 on parallel axes
  float t_end;       // local t of the interval's end, from the start point
  float t_start;     // local t of the start point
  float to_world;    // world t = (local t + t_start) * to_world
  bool hit;          // false: nothing to visit
};

// ClipToLeafBox: the ray is clipped to the header's leaf box (the cells that can hold leaves)
// instead of the root cube, so it starts at the first cell that can hold a leaf and ends after
// the last (issue 19: 17.9 -> 13.2 loop steps a primary ray of the bunny). The entry point is
// computed in double from the box face as from the root's, so the bound E (above) holds as it is
// (tests/unit/test_traversal_exact.cpp runs the oracle's rays with both clips). Without a box
// (all zero, or not inside the root) the root cube.
template <class RayType, bool ClipToLeafBox = true>
OC_HD OC_INLINE RaySetup setup_ray(const OctreeHeader& h, const RayType& ray, float tmin,
                                   float tmax) {
  RaySetup su{};
  su.hit = false;
  for (int k = 0; k < 3; ++k) {
    su.cell[k] = 0;
    su.step[k] = 0;
    su.of[k] = 0.0f;
    su.inv[k] = 0.0f;
  }
  const uint32_t depth = h.depth;
  const double n_cells = double(1u << depth);
  const double r = h.resolution;
  const double inv_r = 1.0 / r;
  // The clip box, cells [box_lo, box_hi) per axis.
  const CellBox& lb = h.leaf_box;
  bool use_box = ClipToLeafBox;
  for (int k = 0; k < 3; ++k)
    use_box = use_box && lb.lo[k] < lb.hi[k] && double(lb.hi[k]) <= n_cells;
  double box_lo[3], box_hi[3];
  for (int k = 0; k < 3; ++k) {
    box_lo[k] = use_box ? double(lb.lo[k]) : 0.0;
    box_hi[k] = use_box ? double(lb.hi[k]) : n_cells;
  }

  // ---- set-up in double ---------------------------------------------------------------------
  double o[3], ol[3], dl[3];
  double dmax = 0.0;
  bool ok = true;
  for (int k = 0; k < 3; ++k) {
    o[k] = double(ray.o[k]);
    const double dk = double(ray.d[k]);
    if (!finite_d(o[k]) || !finite_d(dk)) ok = false;
    ol[k] = dmul_rn(dsub_rn(o[k], h.root_min[k]), inv_r);
    dl[k] = dmul_rn(dk, inv_r);
    const double a = fabs(dl[k]);
    dmax = a > dmax ? a : dmax;
  }
  if (!ok || !(dmax > 0.0) || !finite_d(dmax)) return su;
  // Scale the direction by a power of two so its largest component is in [0.5, 1): local
  // t = world t * 2^e exactly.
  // dmax = f * 2^e2 with f in [0.5, 1); 2^e2 and 2^-e2 built from the exponent bits (no libm
  // call). A subnormal dmax (below 2^-1022) is refused: no component of a real ray is that small
  // in all three axes.
  const int e2 = exponent_of(dmax) + 1;
  if (e2 < -1020 || e2 > 1020) return su;
  const double to_local = pow2(e2), to_world = pow2(-e2);
  double dn[3];
  uint32_t parallel = 0;
  for (int k = 0; k < 3; ++k) {
    dn[k] = dl[k] * to_world;  // exact (power of two) unless it underflows, then parallel anyway
    if (fabs(dn[k]) < 7.888609052210118e-31 /* 2^-100 */) parallel |= 1u << k;
  }
  // Parallel axes: the cell from the double origin, exactly.
  for (int k = 0; k < 3; ++k) {
    if (!(parallel >> k & 1u)) continue;
    const bool down = dn[k] < 0.0;  // a drifting (tiny, not zero) component below the plane
    const double c = exact_cell(o[k], h.root_min[k], r, ol[k], down, -1.0, n_cells);
    if (c < box_lo[k] || c >= box_hi[k]) return su;
    su.cell[k] = uint32_t(c);
  }
  // Root interval, local t.
  double t_enter = -INFINITY, t_exit = INFINITY, inv_dn[3];
  for (int k = 0; k < 3; ++k) {
    inv_dn[k] = 0.0;
    if (parallel >> k & 1u) continue;
    inv_dn[k] = 1.0 / dn[k];
    double ta = dmul_rn(dsub_rn(box_lo[k], ol[k]), inv_dn[k]);
    double tb = dmul_rn(dsub_rn(box_hi[k], ol[k]), inv_dn[k]);
    if (ta > tb) {
      const double s = ta;
      ta = tb;
      tb = s;
    }
    t_enter = ta > t_enter ? ta : t_enter;
    t_exit = tb < t_exit ? tb : t_exit;
  }
  const double lo = double(tmin) * to_local, hi = double(tmax) * to_local;
  const double t_start = t_enter > lo ? t_enter : lo;
  const double t_end = t_exit < hi ? t_exit : hi;
  if (!(t_start < t_end)) return su;
  for (int k = 0; k < 3; ++k) {
    su.step[k] = 0;
    su.of[k] = 0.0f;
    su.inv[k] = 0.0f;
    if (parallel >> k & 1u) continue;
    su.step[k] = dn[k] > 0.0 ? 1 : -1;
    const bool down = dn[k] < 0.0;
    double c, ok_;
    const double c_lo = box_lo[k], c_hi = box_hi[k] - 1.0;
    if (t_start == 0.0) {  // the origin itself: its cell exactly
      ok_ = ol[k];
      c = exact_cell(o[k], h.root_min[k], r, ol[k], down, c_lo, c_hi);
    } else {  // the start point (root or box entry, or tmin), in double
      ok_ = dadd_rn(ol[k], dmul_rn(dn[k], t_start));
      c = floor(ok_);
      if (down && c == ok_) c -= 1.0;
      c = c < c_lo ? c_lo : (c > c_hi ? c_hi : c);
    }
    su.cell[k] = uint32_t(c);
    su.of[k] = float(ok_);
    su.inv[k] = float(inv_dn[k]);
  }
  su.t_end = float(t_end - t_start);  // local t from the start point
  if (!(su.t_end > 0.0f)) return su;
  su.t_start = float(t_start);
  su.to_world = float(to_world);
  su.hit = true;
  return su;
}

template <class RayType, bool ClipToLeafBox = true>
#if defined(__CUDACC__)
__noinline__
#endif
    OC_HD RaySetup
    setup_ray_outlined(const OctreeHeader& h, const RayType& ray, float tmin, float tmax) {
  return setup_ray<RayType, ClipToLeafBox>(h, ray, tmin, tmax);
}

// Visits, front to back, every leaf whose open segment overlaps [tmin, tmax) (world t), as
// visit(leaf_index, t_enter, t_exit, cell) -> bool (false stops), cell = the leaf's integer
// coordinates (uint32_t[3], leaf units from the root's minimum corner). Device- and
// host-callable; no recursion; the stack (node indices) lives in registers / local memory.
// OutlineSetup: the set-up as a call (the default: fewer registers in kernels that inline several
// traversals, the path tracer's) or inlined (measured for the primary-ray benchmark).
// ClipToLeafBox: the ray clipped to the header's leaf box (setup_ray) or, false, to the root cube
// (for the benchmark's before-and-after and the exactness tests).
template <class RayType, class Visitor, bool OutlineSetup = true, bool ClipToLeafBox = true>
OC_HD inline TraversalResult traverse(const OctreeView& tree, const RayType& ray, float tmin,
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
