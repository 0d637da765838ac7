// One triangle to the leaf cells it overlaps (the shell voxelisation), for host and device: the
// CPU builder (octree/build.cpp) and the pipeline (octree/build_pipeline.h) call the same code,
// so both emit the same cells. Device code is built with --fmad=false: every operation rounds
// as on the host (built with -ffp-contract=off).
#pragma once

#include <cmath>
#include <cstdint>

#include "base/hostdev.h"
#include "base/vec3.h"
#include "octree/morton.h"
#include "octree/tri_box.h"

namespace oc {

namespace voxelize_detail {

// Integer cell range [lo, hi] of the closed cells that touch the interval [a, b] (cell units:
// cell i spans [i, i + 1]).
OC_HD OC_INLINE void cell_range(double a, double b, uint32_t cells, int64_t& lo, int64_t& hi) {
  const int64_t l = int64_t(ceil(a)) - 1, h = int64_t(floor(b));
  lo = l > 0 ? l : 0;
  hi = h < int64_t(cells) - 1 ? h : int64_t(cells) - 1;
}

OC_HD OC_INLINE void include(double x, double& lo, double& hi) {
  lo = fmin(lo, x);
  hi = fmax(hi, x);
}

// Range along axis v of the points p0..p(n-1) (a polygon or a segment, its edges closed) whose
// coordinate along axis u lies in [u0, u1]. Empty (lo > hi) when none does.
OC_HD OC_INLINE void slab_extent(const Vec3d* p, int n, int u, int v, double u0, double u1,
                                 double& lo, double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (int i = 0; i < n; ++i) {
    const Vec3d& a = p[i];
    const Vec3d& b = p[(i + 1) % n];
    if (a[u] >= u0 && a[u] <= u1) include(a[v], lo, hi);
    if (a[u] == b[u]) continue;
    const double lines[2] = {u0, u1};
    for (double line : lines) {
      if ((a[u] - line) * (b[u] - line) < 0.0)
        include(a[v] + (line - a[u]) / (b[u] - a[u]) * (b[v] - a[v]), lo, hi);
    }
  }
}

OC_HD OC_INLINE int dominant_axis(const Vec3d& d) {
  const Vec3d m(fabs(d.x), fabs(d.y), fabs(d.z));
  return m.x >= m.y ? (m.x >= m.z ? 0 : 2) : (m.y >= m.z ? 1 : 2);
}

}  // namespace voxelize_detail

// Calls emit(code) with the Morton code of every leaf cell that triangle (a, b, c) overlaps
// (each once). Coordinates are in cell units relative to the root's minimum corner, so every
// cell face is an exact integer plane and a triangle lying on one is seen by the cells on both
// sides. The loop runs over slabs along u, the part of the projected triangle inside each slab
// along v, and the plane's extent inside each column along w (the normal's dominant axis): the
// work is proportional to the cells near the triangle, also for long slivers. A degenerate
// triangle (zero area) is its longest edge.
template <class Emit>
OC_HD void voxelize_triangle(const Vec3d& a, const Vec3d& b, const Vec3d& c, uint32_t cells,
                             Emit&& emit) {
  using namespace voxelize_detail;
  const Vec3d lo = vmin(a, vmin(b, c)), hi = vmax(a, vmax(b, c));
  int64_t r0[3], r1[3];
  for (int k = 0; k < 3; ++k) cell_range(lo[k], hi[k], cells, r0[k], r1[k]);
  if (r0[0] > r1[0] || r0[1] > r1[1] || r0[2] > r1[2]) return;
  const Vec3d half(0.5);
  const Vec3d n = cross(b - a, c - a);
  const bool flat = n.x == 0.0 && n.y == 0.0 && n.z == 0.0;
  Vec3d poly[3] = {a, b, c};
  int count = 3;
  if (flat) {  // the longest edge holds every point of a zero-area triangle
    const double ab = dot(b - a, b - a), bc = dot(c - b, c - b), ca = dot(a - c, a - c);
    if (bc >= ab && bc >= ca) {
      poly[0] = b;
      poly[1] = c;
    } else if (ca >= ab) {
      poly[0] = c;
      poly[1] = a;
    }
    count = 2;
  }
  const Vec3d seg = poly[1] - poly[0];
  const int w = flat ? dominant_axis(seg) : dominant_axis(n);
  const int u = (w + 1) % 3, v = (w + 2) % 3;
  const double d = dot(n, a);  // plane: n . p = d
  int64_t cell[3];
  for (int64_t iu = r0[u]; iu <= r1[u]; ++iu) {
    double v_lo, v_hi;
    slab_extent(poly, count, u, v, double(iu), double(iu + 1), v_lo, v_hi);
    if (v_lo > v_hi) continue;
    int64_t v0, v1;
    cell_range(v_lo, v_hi, cells, v0, v1);
    v0 = v0 > r0[v] ? v0 : r0[v];
    v1 = v1 < r1[v] ? v1 : r1[v];
    for (int64_t iv = v0; iv <= v1; ++iv) {
      double wmin = INFINITY, wmax = -INFINITY;
      if (!flat) {
        for (int corner = 0; corner < 4; ++corner) {
          const double pu = double(iu + (corner & 1)), pv = double(iv + (corner >> 1));
          include((d - n[u] * pu - n[v] * pv) / n[w], wmin, wmax);
        }
      } else {
        // The segment's part over the column [iu, iu+1] x [iv, iv+1], by slab clipping.
        double t0 = 0.0, t1 = 1.0;
        const int axes[2] = {u, v};
        for (int k : axes) {
          const double lo_k = double(k == u ? iu : iv), hi_k = lo_k + 1.0;
          if (seg[k] == 0.0) {
            if (poly[0][k] < lo_k || poly[0][k] > hi_k) t1 = -1.0;
            continue;
          }
          double ta = (lo_k - poly[0][k]) / seg[k], tb = (hi_k - poly[0][k]) / seg[k];
          if (ta > tb) {
            const double s = ta;
            ta = tb;
            tb = s;
          }
          t0 = fmax(t0, ta);
          t1 = fmin(t1, tb);
        }
        if (t0 > t1) continue;
        include(poly[0][w] + t0 * seg[w], wmin, wmax);
        include(poly[0][w] + t1 * seg[w], wmin, wmax);
      }
      int64_t w0, w1;
      cell_range(fmax(wmin, lo[w]), fmin(wmax, hi[w]), cells, w0, w1);
      w0 = w0 > r0[w] ? w0 : r0[w];
      w1 = w1 < r1[w] ? w1 : r1[w];
      cell[u] = iu;
      cell[v] = iv;
      for (int64_t iw = w0; iw <= w1; ++iw) {
        cell[w] = iw;
        const Vec3d center(double(cell[0]) + 0.5, double(cell[1]) + 0.5, double(cell[2]) + 0.5);
        if (tri_box_overlap(center, half, a, b, c))
          emit(morton_encode(uint32_t(cell[0]), uint32_t(cell[1]), uint32_t(cell[2])));
      }
    }
  }
}

}  // namespace oc
