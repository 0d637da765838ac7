#include "app/viewer_core/wireframe_split.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace oc {

namespace {

// Pixels per world unit at unit depth: image height / (2 tan(fov / 2)).
double pixels_per_unit(const Camera& camera, int image_height) {
  return double(std::max(1, image_height)) /
         (2.0 * std::tan(double(camera.fov_y_deg) * M_PI / 360.0));
}

Vec3d forward_of(const Camera& camera) {
  return normalize(Vec3d(camera.target) - Vec3d(camera.eye));
}

}  // namespace

double box_pixels(const WireBox& box, const Camera& camera, int image_height) {
  const double half = 0.5 * double(box.size);
  const Vec3d centre(box.lo[0] + half, box.lo[1] + half, box.lo[2] + half);
  const double depth = dot(centre - Vec3d(camera.eye), forward_of(camera));
  if (!(depth > 0.0)) return std::numeric_limits<double>::infinity();
  return double(box.size) * pixels_per_unit(camera, image_height) / depth;
}

void split_wire_boxes(const WireframeBoxes& boxes, const WireRange& range, const Camera& camera,
                      int image_height, double max_outline_px, double max_point_px,
                      WireSplit& out) {
  out.outlines.clear();
  out.points.clear();
  out.edges.clear();
  const size_t end = std::min(boxes.boxes.size(), range.first + range.count);
  if (range.first >= end) return;
  const Vec3d eye(camera.eye), forward = forward_of(camera);
  const double px_per_unit = pixels_per_unit(camera, image_height);
  constexpr double kHalfDiagonal = 0.8660254037844386;  // sqrt(3) / 2, of a unit cube
  for (size_t i = range.first; i < end; ++i) {
    const WireBox& b = boxes.boxes[i];
    const double size = double(b.size), half = 0.5 * size;
    const Vec3d centre(b.lo[0] + half, b.lo[1] + half, b.lo[2] + half);
    const double depth = dot(centre - eye, forward);
    // Pixels of the edge = size * px_per_unit / depth, compared without the division.
    const bool in_front = depth > kHalfDiagonal * size;
    const double px_depth = size * px_per_unit;
    if (in_front && px_depth < max_outline_px * depth)
      out.outlines.push_back(uint32_t(i));
    else if (in_front && px_depth < max_point_px * depth)
      out.points.push_back(uint32_t(i));
    else
      out.edges.push_back(uint32_t(i));
  }
}

}  // namespace oc
