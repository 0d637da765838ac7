// Exact-as-double triangle / axis-aligned box overlap by the separating-axis theorem
// (Akenine-Moller's 13 axes: 3 box normals, the triangle normal, 9 edge cross products).
// Host and device (OC_HD; device code built with --fmad=false rounds as the host).
// Boxes are closed: a triangle that only touches a box face counts as overlapping, so every
// point of every triangle lies in at least one overlapping leaf.
#pragma once

#include <cmath>

#include "base/hostdev.h"
#include "base/vec3.h"

namespace oc {

namespace detail {
OC_HD OC_INLINE bool separated_on_axis(const Vec3d& axis, const Vec3d& v0, const Vec3d& v1,
                                       const Vec3d& v2, const Vec3d& half) {
  const double p0 = dot(axis, v0), p1 = dot(axis, v1), p2 = dot(axis, v2);
  const double r = half.x * fabs(axis.x) + half.y * fabs(axis.y) + half.z * fabs(axis.z);
  const double lo = fmin(p0, fmin(p1, p2));
  const double hi = fmax(p0, fmax(p1, p2));
  return lo > r || hi < -r;
}
}  // namespace detail

// center, half: the box; a, b, c: the triangle's vertices (same frame).
OC_HD OC_INLINE bool tri_box_overlap(const Vec3d& center, const Vec3d& half, const Vec3d& a,
                                     const Vec3d& b, const Vec3d& c) {
  const Vec3d v0 = a - center, v1 = b - center, v2 = c - center;
  // Box face normals: the triangle's bounding box against the box.
  for (int k = 0; k < 3; ++k) {
    const double lo = fmin(v0[k], fmin(v1[k], v2[k]));
    const double hi = fmax(v0[k], fmax(v1[k], v2[k]));
    if (lo > half[k] || hi < -half[k]) return false;
  }
  const Vec3d e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  // Triangle plane against the box.
  const Vec3d n = cross(e0, e1);
  const double r = half.x * fabs(n.x) + half.y * fabs(n.y) + half.z * fabs(n.z);
  if (fabs(dot(n, v0)) > r) return false;
  // Edge cross products.
  const Vec3d edges[3] = {e0, e1, e2};
  for (const Vec3d& e : edges) {
    if (detail::separated_on_axis(Vec3d(0, -e.z, e.y), v0, v1, v2, half)) return false;
    if (detail::separated_on_axis(Vec3d(e.z, 0, -e.x), v0, v1, v2, half)) return false;
    if (detail::separated_on_axis(Vec3d(-e.y, e.x, 0), v0, v1, v2, half)) return false;
  }
  return true;
}

}  // namespace oc
