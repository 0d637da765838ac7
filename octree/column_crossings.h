// One triangle's crossings with the lattice columns along an axis (the column parity of
// octree/column_parity.h), for host and device: the CPU solid fill and coverage
// (octree/solid_fill.cpp, octree/coverage.cpp) and the pipeline (octree/build_pipeline.h) call
// the same code, so both find the same crossings to the bit. Device code is built with
// --fmad=false (every operation rounds as on the host, built with -ffp-contract=off).
//
// Frame: lattice units relative to the root's minimum corner (lattice cell i spans [i, i + 1],
// its sample at i + 0.5); box_lo, box_hi: the lattice cells (inclusive) the mesh's box touches.
#pragma once

#include <cmath>
#include <cstdint>

#include "base/hostdev.h"
#include "base/vec3.h"

namespace oc {

namespace crossing_detail {

// Edge function of the canonical edge (lower vertex index first), so both triangles sharing an
// edge evaluate the same rounded number and the top-left rule counts a column on it once.
OC_HD OC_INLINE double edge_function(const double* pa, const double* pb, double pu, double pv) {
  return (pb[0] - pa[0]) * (pv - pa[1]) - (pb[1] - pa[1]) * (pu - pa[0]);
}

// A projected triangle, set up once for point tests with the top-left rule: p[i] are (u, v) of
// the vertices, id[i] their mesh indices.
struct Projected {
  const double* from[3];  // edge k's canonical end points (lower mesh index first)
  const double* to[3];
  bool forward[3];  // the triangle walks edge k (k -> k + 1) in canonical direction
  bool own[3];      // edge k owns the points on it (top-left rule, for this orientation)
  double area;      // signed, twice the projected area
};

// False for a zero-area projection (no column crosses it).
OC_HD OC_INLINE bool project(const double p[3][2], const uint32_t id[3], Projected& t) {
  // Orientation from the signed area.
  t.area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
  if (t.area == 0.0) return false;
  for (int k = 0; k < 3; ++k) {
    const int i = k, j = (k + 1) % 3;
    t.forward[k] = id[i] < id[j];
    t.from[k] = t.forward[k] ? p[i] : p[j];
    t.to[k] = t.forward[k] ? p[j] : p[i];
    // Direction of the edge as the triangle walks it (i -> j); for a clockwise triangle the walk
    // direction flips, and so does ownership.
    const double du = p[j][0] - p[i][0], dv = p[j][1] - p[i][1];
    const bool owns = dv > 0.0 || (dv == 0.0 && du < 0.0);
    t.own[k] = t.area > 0.0 ? owns : !owns;
  }
  return true;
}

// Point (pu, pv) inside the projected triangle, with its barycentric weights.
OC_HD OC_INLINE bool inside_2d(const Projected& t, double pu, double pv, double& b0, double& b1,
                               double& b2) {
  double e[3];
  const double s = t.area > 0.0 ? 1.0 : -1.0;
  for (int k = 0; k < 3; ++k) {
    const double f = edge_function(t.from[k], t.to[k], pu, pv);
    e[k] = t.forward[k] ? f : -f;
    const double ek = e[k] * s;
    if (ek < 0.0 || (ek == 0.0 && !t.own[k])) return false;
  }
  // Barycentric weights of the vertex opposite each edge.
  b0 = e[1] / t.area;
  b1 = e[2] / t.area;
  b2 = e[0] / t.area;
  return true;
}

}  // namespace crossing_detail

// Lattice cells [i0, i1] along an axis whose centres (i + 0.5) lie within [min(a, b, c),
// max(a, b, c)], clamped to [box_lo, box_hi] (empty when i0 > i1).
OC_HD OC_INLINE void centre_range_of(double a, double b, double c, int64_t box_lo, int64_t box_hi,
                                     int64_t& i0, int64_t& i1) {
  const int64_t l = int64_t(ceil(fmin(a, fmin(b, c)) - 0.5));
  const int64_t h = int64_t(floor(fmax(a, fmax(b, c)) - 0.5));
  i0 = box_lo > l ? box_lo : l;
  i1 = box_hi < h ? box_hi : h;
}

// Calls emit(iu, iv, depth) for each column (iu, iv) along axis w (u = w + 1, v = w + 2, mod 3)
// with iu in [iu_lo, iu_hi] and inside the box, whose centre the projected triangle holds by the
// top-left rule; depth is the crossing's w, lattice units. p: the vertices (lattice units), id:
// their mesh indices (the canonical edge order).
template <class Emit>
OC_HD void triangle_column_crossings(const Vec3d p[3], const uint32_t id[3], int w,
                                     const int64_t box_lo[3], const int64_t box_hi[3],
                                     int64_t iu_lo, int64_t iu_hi, Emit&& emit) {
  using namespace crossing_detail;
  const int u = (w + 1) % 3, v = (w + 2) % 3;
  double q[3][2];
  double qw[3];
  for (int k = 0; k < 3; ++k) {
    q[k][0] = p[k][u];
    q[k][1] = p[k][v];
    qw[k] = p[k][w];
  }
  // Column centres (i + 0.5) inside the projected bounding box.
  int64_t i0, i1, j0, j1;
  centre_range_of(p[0][u], p[1][u], p[2][u], box_lo[u], box_hi[u], i0, i1);
  centre_range_of(p[0][v], p[1][v], p[2][v], box_lo[v], box_hi[v], j0, j1);
  i0 = i0 > iu_lo ? i0 : iu_lo;
  i1 = i1 < iu_hi ? i1 : iu_hi;
  Projected t;
  if (i0 > i1 || j0 > j1 || !project(q, id, t)) return;
  for (int64_t i = i0; i <= i1; ++i)
    for (int64_t j = j0; j <= j1; ++j) {
      double l0, l1, l2;
      if (!inside_2d(t, double(i) + 0.5, double(j) + 0.5, l0, l1, l2)) continue;
      emit(i, j, l0 * qw[0] + l1 * qw[1] + l2 * qw[2]);
    }
}

}  // namespace oc
