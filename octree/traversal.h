// Octree traversal: a parametric (Revelles-style) walk of the 64-tree (octree/tree64.h): nodes
// of 4 x 4 x 4 cells at every level, the bottom level the bricks of 4 x 4 x 4 leaves (a 64-bit
// occupancy mask, octree/octree.h), one digital differential analyser stepping on integer cell
// coordinates at the current level, the path's ancestors kept whole in a stack by level.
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
#include "octree/tree64.h"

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
#pragma unroll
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
#pragma unroll
  for (int k = 0; k < 3; ++k)
    use_box = use_box && lb.lo[k] < lb.hi[k] && double(lb.hi[k]) <= n_cells;
  double box_lo[3], box_hi[3];
#pragma unroll
  for (int k = 0; k < 3; ++k) {
    box_lo[k] = use_box ? double(lb.lo[k]) : 0.0;
    box_hi[k] = use_box ? double(lb.hi[k]) : n_cells;
  }

  // ---- set-up in double ---------------------------------------------------------------------
  double o[3], ol[3], dl[3];
  double dmax = 0.0;
  bool ok = true;
#pragma unroll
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
#pragma unroll
  for (int k = 0; k < 3; ++k) {
    dn[k] = dl[k] * to_world;  // exact (power of two) unless it underflows, then parallel anyway
    if (fabs(dn[k]) < 7.888609052210118e-31 /* 2^-100 */) parallel |= 1u << k;
  }
  // Parallel axes: the cell from the double origin, exactly.
#pragma unroll
  for (int k = 0; k < 3; ++k) {
    if (!(parallel >> k & 1u)) continue;
    const bool down = dn[k] < 0.0;  // a drifting (tiny, not zero) component below the plane
    const double c = exact_cell(o[k], h.root_min[k], r, ol[k], down, -1.0, n_cells);
    if (c < box_lo[k] || c >= box_hi[k]) return su;
    su.cell[k] = uint32_t(c);
  }
  // Root interval, local t.
  double t_enter = -INFINITY, t_exit = INFINITY, inv_dn[3];
#pragma unroll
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
#pragma unroll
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

// Two bits v = b1 b0 spread to bit 0 and bit 3 (b0 | b1 << 3): (v * 5) & 9 for v < 4.
OC_HD OC_INLINE uint32_t spread2(uint32_t v) {
  return ((v & 3u) * 5u) & 9u;
}
// The cell's 6-bit Morton index within its node, for cells of edge 2^sh leaves (brick_bit of
// the coordinates >> sh, in fewer operations).
OC_HD OC_INLINE uint32_t cell_bit(const uint32_t c[3], uint32_t sh) {
  return spread2(c[0] >> sh) | spread2(c[1] >> sh) << 1 | spread2(c[2] >> sh) << 2;
}

// Index of the highest set bit of x != 0.
OC_HD OC_INLINE uint32_t high_bit(uint32_t x) {
#if OC_ON_DEVICE
  return 31u - uint32_t(__clz(x));
#else
  return 31u - uint32_t(__builtin_clz(x));
#endif
}

// A node of the 64-tree at level l: bricks for level 0, else the upper levels (octree/tree64.h).
OC_HD OC_INLINE OctreeBrick load_node64(const OctreeView& tree, uint32_t l, uint32_t index) {
  return load_brick((l == 0 ? tree.bricks : tree.upper64) + index);
}

// Visits, front to back, every leaf whose open segment overlaps [tmin, tmax) (world t), as
// visit(leaf_index, t_enter, t_exit, cell) -> bool (false stops), cell = the leaf's integer
// coordinates (uint32_t[3], leaf units from the root's minimum corner). Device- and
// host-callable; no recursion.
//
// The walk is over the 64-tree (octree/tree64.h): at every level a cell of edge 4^l leaves in a
// node of 4 x 4 x 4 cells. One loop, each iteration one of: visit the current leaf; descend into
// the current occupied cell (its sub-cell per axis from the three inner planes' parameters
// against the current t, no branches); or step across the nearest exit plane (the axis chosen by
// compares, its operands selected, the same code for every level and axis). A step that leaves
// the current node finds the lowest common ancestor of the old and new cell from the highest
// changed bit of the stepped coordinate (one instruction), and re-seats the new cell from there
// by child-mask tests only: where every node down to the current level exists (a move between
// sibling bricks, the common case) the fine state is kept, with no plane tests and no iteration
// of its own; else the walk goes on at the first empty cell's level. No stack: the current node,
// its parent and the root are held in registers, and an ancestor further up is found again from
// the root along the cell's path.
//
// The leaves visited and their parameters are those of a plain leaf-by-leaf walk of the merged
// plane crossings (each plane's t from the one formula, ties crossed together before any visit), so
// they equal the binary traversal's (octree/traversal_binary.h) on every ray; the tests check both
// against each other and against the exact oracle.
// OutlineSetup: the set-up inlined (the default: 1.23-1.40x for the report model's kernels on an
// H100, BENCHMARKS.md) or as a call (the physical medium's kernel, which inlines several
// traversals and runs 7% slower with the set-up inlined, its registers already under the cap).
// ClipToLeafBox: the ray clipped to the header's leaf box (setup_ray) or, false, to the root cube
// (for the benchmark's before-and-after and the exactness tests).
template <class RayType, class Visitor, bool OutlineSetup = false, bool ClipToLeafBox = true>
OC_HD inline TraversalResult traverse(const OctreeView& tree, const RayType& ray, float tmin,
                                      float tmax, Visitor& visit) {
  TraversalResult res{true, 0};
  const OctreeHeader& h = tree.header;
  const RaySetup su = OutlineSetup ? setup_ray_outlined<RayType, ClipToLeafBox>(h, ray, tmin, tmax)
                                   : setup_ray<RayType, ClipToLeafBox>(h, ray, tmin, tmax);
  if (!su.hit) return res;
  const uint32_t cell[3] = {su.cell[0], su.cell[1], su.cell[2]};
  const float of[3] = {su.of[0], su.of[1], su.of[2]};
  const float inv[3] = {su.inv[0], su.inv[1], su.inv[2]};
  const int32_t step[3] = {su.step[0], su.step[1], su.step[2]};
  const float t_end_f = su.t_end, t_start_f = su.t_start, to_world_f = su.to_world;
  auto world_t = [&](float t) { return mul_rn(add_rn(t, t_start_f), to_world_f); };
  // A plane's parameter from its index P held as a float (exact: P < 2^24), so the loop converts
  // no integers: the same value as tplane(k, P) = (float(P) - of) / d of the set-up's convention.
  auto tplane_f = [&](int k, float pf) { return mul_rn(sub_rn(pf, of[k]), inv[k]); };

  // ---- descent from the root to the deepest node containing the start cell ----------------
  // No stack: the current node, its parent and the root are held in registers; an ancestor
  // further up is found again from the root along the cell's path (integer child-mask tests and
  // loads of the few upper nodes, which stay in cache), which a step needs only when it leaves
  // the parent's node too.
  const uint32_t top = levels64(h.depth) - 1;  // the root's level
  const OctreeBrick root = load_node64(tree, top, 0);
  uint32_t l = top;
  OctreeBrick nd = root;     // the current node (level l)
  OctreeBrick par{0, 0, 0};  // its parent (level l + 1), when l < top
  while (l > 0) {
    const uint32_t bit = cell_bit(cell, 2u * l);
    if (!(nd.mask >> bit & 1ull)) break;
    const uint32_t index = nd.first_leaf + popcount64(nd.mask & ((1ull << bit) - 1ull));
    par = nd;
    --l;
    nd = load_node64(tree, l, index);
  }
  uint32_t sh = 2u * l;  // log2 of the current cell's edge, leaves
  uint32_t cur[3];
  float pl[3], tx[3];  // per axis: the current cell's exit plane (index as a float) and its t
  float dpl[3];        // per axis: the step of the exit plane, +-(cell edge) as a float
  // Every axis at the current level from the cell coordinates (the one place with conversions).
  auto seat_all = [&]() {
    const uint32_t size = 1u << sh;
    const float fsize = float(size);
#pragma unroll
    for (int k = 0; k < 3; ++k) {
      pl[k] = float(step[k] > 0 ? cur[k] + size : cur[k]);
      tx[k] = step[k] == 0 ? oc_inf() : tplane_f(k, pl[k]);
      dpl[k] = step[k] > 0 ? fsize : -fsize;
    }
  };
#pragma unroll
  for (int k = 0; k < 3; ++k) cur[k] = cell[k] >> sh << sh;
  seat_all();
  uint32_t bit = cell_bit(cur, sh);  // the current cell's bit in nd
  float t_cur = 0.0f;

  for (;;) {
    ++res.steps;
    const float t_out = min_nn(tx[0], min_nn(tx[1], tx[2]));
    if (t_out > t_cur && (nd.mask >> bit & 1ull)) {
      const uint32_t index = nd.first_leaf + popcount64(nd.mask & ((1ull << bit) - 1ull));
      if (l == 0) {
        if (!visit(index, world_t(t_cur), world_t(min_nn(t_out, t_end_f)), cur)) {
          res.completed = false;
          return res;
        }
      } else {  // descend: the sub-cell from the inner planes crossed by t_cur
        par = nd;
        --l;
        nd = load_node64(tree, l, index);
        sh -= 2u;
        const uint32_t s = 1u << sh;
        const float fs = float(s);
#pragma unroll
        for (int k = 0; k < 3; ++k) {
          if (step[k] == 0) {
            cur[k] = cell[k] >> sh << sh;
            continue;
          }
          const float fb = float(cur[k]);  // the cell's low plane; the inner ones fb + i fs
          const float f1 = add_rn(fb, fs), f2 = add_rn(f1, fs), f3 = add_rn(f2, fs);
          const uint32_t crossed = uint32_t(tplane_f(k, f1) <= t_cur) +
                                   uint32_t(tplane_f(k, f2) <= t_cur) +
                                   uint32_t(tplane_f(k, f3) <= t_cur);
          const uint32_t jk = step[k] > 0 ? crossed : 3u - crossed;
          cur[k] += jk << sh;
          // The exit plane: the sub-cell's top (step > 0) or bottom, one of fb .. fb + 4 fs.
          const uint32_t e = step[k] > 0 ? jk + 1u : jk;
          pl[k] = e == 0 ? fb : (e == 1 ? f1 : (e == 2 ? f2 : (e == 3 ? f3 : add_rn(f3, fs))));
          tx[k] = tplane_f(k, pl[k]);
          dpl[k] = step[k] > 0 ? fs : -fs;
        }
        bit = cell_bit(cur, sh);
        continue;
      }
    }
    // Step across the nearest exit plane (ties: x, then y, then z).
    if (t_out >= t_end_f) return res;
    t_cur = t_out;
    const int a = (tx[0] <= tx[1] && tx[0] <= tx[2]) ? 0 : (tx[1] <= tx[2] ? 1 : 2);
    const uint32_t ca = a == 0 ? cur[0] : (a == 1 ? cur[1] : cur[2]);
    const int32_t sa = a == 0 ? step[0] : (a == 1 ? step[1] : step[2]);
    const uint32_t next = ca + uint32_t(sa) * (1u << sh);
    const uint32_t m = high_bit(next ^ ca) >> 1;  // the lowest level whose node holds both
    if (m > top) return res;                      // left the root
    uint32_t j = l;
    if (m > l) {  // re-seat from the common ancestor, down along the new cell's path
      uint32_t nc[3] = {cur[0], cur[1], cur[2]};
#pragma unroll
      for (int k = 0; k < 3; ++k)
        if (k == a) nc[k] = next;
      // The ancestor at level m: the parent, else found again from the root (the path above m
      // is the old cell's, which the new one shares). The walk writes nd and par in place.
      bool moved = false;  // par already holds the parent of nd
      if (m == l + 1) {
        nd = par;
        j = m;
      } else {
        nd = root;
        j = top;
        while (j > m) {
          const uint32_t b = cell_bit(nc, 2u * j);
          const uint32_t index = nd.first_leaf + popcount64(nd.mask & ((1ull << b) - 1ull));
          par = nd;
          moved = true;
          --j;
          nd = load_node64(tree, j, index);
        }
      }
      // Down from m along the new cell's path while the cells are occupied, to level l at most.
      while (j > l) {
        const uint32_t b = cell_bit(nc, 2u * j);
        if (!(nd.mask >> b & 1ull)) break;
        const uint32_t index = nd.first_leaf + popcount64(nd.mask & ((1ull << b) - 1ull));
        par = nd;
        moved = true;
        --j;
        nd = load_node64(tree, j, index);
      }
      // Stopped at the parent itself: its own parent, found from the root.
      if (!moved && j < top) {
        OctreeBrick q = root;
        for (uint32_t i = top; i > j + 1; --i) {
          const uint32_t b = cell_bit(nc, 2u * i);
          q = load_node64(tree, i - 1, q.first_leaf + popcount64(q.mask & ((1ull << b) - 1ull)));
        }
        par = q;
      }
    }
    if (j == l) {  // the same level: only the stepped axis changes, its plane one cell on
      const uint32_t local = next >> sh & 3u;
      bit = (bit & ~(9u << a)) | spread2(local) << a;
#pragma unroll
      for (int k = 0; k < 3; ++k)
        if (k == a) {
          cur[k] = next;
          pl[k] = add_rn(pl[k], dpl[k]);
          tx[k] = tplane_f(k, pl[k]);
        }
    } else {  // the first empty cell on the path, at level j: every axis at its size
      l = j;
      sh = 2u * j;
#pragma unroll
      for (int k = 0; k < 3; ++k) cur[k] = (k == a ? next : cur[k]) >> sh << sh;
      seat_all();
      bit = cell_bit(cur, sh);
    }
  }
}

}  // namespace oc
