// Orbit, pan, dolly and framing on the path tracer's own Camera (render/camera.h). Pure math,
// header-only (the unit tests use it without the viewer library).
//
// Units: positions in world units (the normalised model frame), angles in radians, pan distances
// in framebuffer pixels. The camera's `up` is the orbit axis and is never changed; the eye's polar
// angle from `up` stays inside [kMinPolar, pi - kMinPolar], so forward never becomes parallel to up
// and make_camera_frame always gets a valid basis. Every function returns its input unchanged
// (bit for bit) when asked to move by zero, so a click that moves nothing resets nothing.
#pragma once

#include <algorithm>
#include <cmath>

#include "render/camera.h"

namespace oc {

constexpr double kMinPolar = 1e-3;     // radians kept between the view and the up axis
constexpr double kMinDistance = 1e-3;  // world units, eye to target
constexpr double kMaxDistance = 1e3;

// The camera's basis as make_camera_frame builds it, in double: forward = normalise(target - eye),
// right = normalise(forward x up), true up = right x forward.
struct CameraBasis {
  Vec3d forward, right, up;
  double distance;  // |target - eye|, world units
};

inline CameraBasis camera_basis(const Camera& c) {
  CameraBasis b;
  const Vec3d d = Vec3d(c.target) - Vec3d(c.eye);
  b.distance = length(d);
  b.forward = d / b.distance;
  b.right = normalize(cross(b.forward, Vec3d(c.up)));
  b.up = cross(b.right, b.forward);
  return b;
}

// The orbit's rate for a left drag: a drag across half the image's width turns the view by 90
// degrees, whatever the window's size (radians per window unit; image_width in window units).
inline double orbit_radians_per_unit(double image_width) {
  return 3.14159265358979323846 / (image_width > 1.0 ? image_width : 1.0);
}

// Rotates the eye about the line through the target parallel to `up`: yaw (right-handed about up)
// first, then pitch (positive raises the eye towards up). Distance to the target is kept.
inline Camera orbit(const Camera& c, double yaw, double pitch) {
  if (yaw == 0.0 && pitch == 0.0) return c;
  const CameraBasis b = camera_basis(c);
  const Vec3d u = normalize(Vec3d(c.up));
  const Vec3d offset = Vec3d(c.eye) - Vec3d(c.target);
  // Horizontal direction from the target towards the eye (perpendicular to up): right x up.
  const Vec3d h = normalize(cross(b.right, u));
  const double along = dot(offset, u);
  const double across = length(offset - u * along);
  double polar = std::atan2(across, along);  // 0 = eye straight above the target
  polar = std::clamp(polar - pitch, kMinPolar, M_PI - kMinPolar);
  // Rodrigues for h perpendicular to u: h cos + (u x h) sin.
  const Vec3d h2 = h * std::cos(yaw) + cross(u, h) * std::sin(yaw);
  const Vec3d eye = Vec3d(c.target) + (h2 * std::sin(polar) + u * std::cos(polar)) * b.distance;
  Camera out = c;
  out.eye = Vec3(eye);
  return out;
}

// Moves eye and target together in the view plane so that a point at the target's depth follows
// the cursor: dx_px to the right and dy_px down (framebuffer pixels) in an image height_px high.
inline Camera pan(const Camera& c, double dx_px, double dy_px, int height_px) {
  if ((dx_px == 0.0 && dy_px == 0.0) || height_px <= 0) return c;
  const CameraBasis b = camera_basis(c);
  const double world_per_px =
      2.0 * b.distance * std::tan(double(c.fov_y_deg) * M_PI / 360.0) / double(height_px);
  const Vec3d move = (b.right * -dx_px + b.up * dy_px) * world_per_px;
  Camera out = c;
  out.eye = Vec3(Vec3d(c.eye) + move);
  out.target = Vec3(Vec3d(c.target) + move);
  return out;
}

// Moves the eye along the view towards the target (steps > 0, the mouse wheel away from the user)
// or away from it: each step scales the distance by 0.85. The distance stays in
// [kMinDistance, kMaxDistance].
inline Camera dolly(const Camera& c, double steps) {
  if (steps == 0.0) return c;
  const Vec3d offset = Vec3d(c.eye) - Vec3d(c.target);
  const double d = length(offset);
  const double d2 = std::clamp(d * std::pow(0.85, steps), kMinDistance, kMaxDistance);
  if (d2 == d) return c;
  Camera out = c;
  out.eye = Vec3(Vec3d(c.target) + offset * (d2 / d));
  return out;
}

// Looks at the box [lo, hi] (world units) along the current view direction from the distance at
// which the box's bounding sphere just fits the narrower of the two fields of view, plus a 5%
// margin. aspect = width / height of the image.
inline Camera frame_box(const Camera& c, const Vec3d& lo, const Vec3d& hi, double aspect) {
  const CameraBasis b = camera_basis(c);
  const Vec3d center = (lo + hi) * 0.5;
  const double radius = 0.5 * length(hi - lo);
  const double half_y = double(c.fov_y_deg) * M_PI / 360.0;
  const double half_x = std::atan(std::tan(half_y) * aspect);
  const double half = std::min(half_y, half_x);
  const double d = std::clamp(1.05 * radius / std::sin(half), kMinDistance, kMaxDistance);
  Camera out = c;
  out.target = Vec3(center);
  out.eye = Vec3(center - b.forward * d);
  return out;
}

// Whether every corner of the box [lo, hi] (world units) projects inside the image (aspect =
// width / height) with at most `fill` of the half-width and half-height used (1 = up to the edge),
// in front of the eye.
inline bool box_in_view(const Camera& c, const Vec3d& lo, const Vec3d& hi, double aspect,
                        double fill = 1.0) {
  const CameraBasis b = camera_basis(c);
  const double ty = std::tan(double(c.fov_y_deg) * M_PI / 360.0) * fill;
  const double tx = ty * aspect;
  for (int k = 0; k < 8; ++k) {
    const Vec3d p((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
    const Vec3d v = p - Vec3d(c.eye);
    const double z = dot(v, b.forward);
    if (!(z > 0.0)) return false;
    if (std::abs(dot(v, b.right)) > tx * z || std::abs(dot(v, b.up)) > ty * z) return false;
  }
  return true;
}

// The start view for an image of this aspect: the camera unchanged (bit for bit) when the box
// [lo, hi] already shows whole; else the eye backs away from the target along the view, to the
// nearest distance at which every corner fits within 95% of the half-width and half-height (a
// narrow image, the panel's side of a small window, gets the whole model, not a crop of it).
inline Camera back_off_to_fit(const Camera& c, const Vec3d& lo, const Vec3d& hi, double aspect) {
  if (!(aspect > 0.0) || box_in_view(c, lo, hi, aspect)) return c;
  const CameraBasis b = camera_basis(c);
  const double ty = std::tan(double(c.fov_y_deg) * M_PI / 360.0) * 0.95;
  const double tx = ty * aspect;
  // A corner p with offsets x, y (right, up) and z (forward) from the target, seen from the eye
  // at target - forward * d, is inside when |x| <= tx (d + z) and |y| <= ty (d + z).
  double d = b.distance;
  for (int k = 0; k < 8; ++k) {
    const Vec3d p((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
    const Vec3d v = p - Vec3d(c.target);
    const double z = dot(v, b.forward);
    d = std::max(d, std::abs(dot(v, b.right)) / tx - z);
    d = std::max(d, std::abs(dot(v, b.up)) / ty - z);
  }
  d = std::clamp(d, kMinDistance, kMaxDistance);
  Camera out = c;
  out.eye = Vec3(Vec3d(c.target) - b.forward * d);
  return out;
}

// The light moved by a ctrl + left drag: about the line through the view's target parallel to its
// up, `right` radians towards the image's right (the sign follows which side of the target the
// light is on, so the light follows the mouse) and `up` radians of elevation towards up (the
// polar angle kept inside [kMinPolar, pi - kMinPolar]). Its distance to the target is kept. A
// light at the target, or a move of zero, returns the light unchanged.
inline Vec3 orbit_light(const Camera& view, const Vec3& light, double right, double up) {
  if (right == 0.0 && up == 0.0) return light;
  const Vec3d target(view.target), u = normalize(Vec3d(view.up));
  const Vec3d offset = Vec3d(light) - target;
  const double r = length(offset);
  if (!(r > kMinDistance)) return light;
  const CameraBasis b = camera_basis(view);
  const double along = dot(offset, u);
  const Vec3d horizontal = offset - u * along;
  const double across = length(horizontal);
  // Straight above or below the target: the horizontal direction towards the viewer.
  const Vec3d h = across > 1e-9 * r ? horizontal / across : normalize(cross(b.right, u));
  const double sign = dot(cross(u, h), b.right) < 0.0 ? -1.0 : 1.0;
  const double yaw = sign * right;
  const double polar = std::clamp(std::atan2(across, along) - up, kMinPolar, M_PI - kMinPolar);
  const Vec3d h2 = h * std::cos(yaw) + cross(u, h) * std::sin(yaw);
  return Vec3(target + (h2 * std::sin(polar) + u * std::cos(polar)) * r);
}

// Where world point p appears in an image of image_w x image_h pixels seen by camera c (pixel
// units, origin top left, y down; the path tracer's pinhole: vertical field of view, square
// pixels). False when p is not in front of the camera.
inline bool project_to_image(const Camera& c, const Vec3& p, double image_w, double image_h,
                             double& x, double& y) {
  const CameraBasis b = camera_basis(c);
  const Vec3d d = Vec3d(p) - Vec3d(c.eye);
  const double z = dot(d, b.forward);
  if (!(z > 1e-9 * b.distance)) return false;
  const double k = 0.5 * image_h / (z * std::tan(double(c.fov_y_deg) * M_PI / 360.0));
  x = 0.5 * image_w + dot(d, b.right) * k;
  y = 0.5 * image_h - dot(d, b.up) * k;
  return true;
}

}  // namespace oc
