// The turntable: the camera orbited about the line through its target parallel to its `up`
// (render/camera.h), keeping the distance to the target and the elevation above the plane
// through the target perpendicular to up. Used by `octocloud render --turntable N` and the
// viewer's auto-orbit. Pure math, header-only, host only. Positions in world units, angles in
// radians (right-handed about up: seen from above, counter-clockwise).
#pragma once

#include <cmath>

#include "render/camera.h"

namespace oc {

// The camera turned by `angle` radians about the axis (target, up). Computed in double from the
// start camera each time (never accumulated), so frame k of N is the same whatever came before.
inline Camera turntable_camera(const Camera& start, double angle) {
  const Vec3d t(start.target), u0(start.up);
  const Vec3d u = u0 / length(u0);
  const Vec3d offset = Vec3d(start.eye) - t;
  // Rodrigues: v cos + (u x v) sin + u (u . v)(1 - cos).
  const double c = std::cos(angle), s = std::sin(angle);
  const Vec3d rotated = offset * c + cross(u, offset) * s + u * (dot(u, offset) * (1.0 - c));
  Camera out = start;
  out.eye = Vec3(t + rotated);
  return out;
}

// Frame k of n evenly spaced frames of a full turn (frame 0 is the start camera itself).
inline Camera turntable_frame(const Camera& start, int k, int n) {
  if (k == 0) return start;
  return turntable_camera(start, 2.0 * M_PI * double(k) / double(n));
}

}  // namespace oc
