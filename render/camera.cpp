#include "render/camera.h"

#include "render/scene_fields.h"

namespace oc {

// Every row of the table (render/scene_fields.h, guarded there).
bool operator==(const Camera& a, const Camera& b) {
  return fields_equal(kCameraFields, a, b);
}

CameraFrame make_camera_frame(const Camera& cam, int width, int height) {
  CameraFrame f;
  // The basis in double (no overflow for huge or tiny inputs), then rounded once to float.
  const Vec3d forward = normalize(Vec3d(cam.target) - Vec3d(cam.eye));
  const Vec3d right = normalize(cross(forward, normalize(Vec3d(cam.up))));
  f.eye = cam.eye;
  f.forward = Vec3(forward);
  f.right = Vec3(right);
  f.up = Vec3(cross(right, forward));
  const double t = std::tan(double(cam.fov_y_deg) * 3.14159265358979323846 / 360.0);
  f.tan_half_y = float(t);
  f.tan_half_x = float(t * double(width) / double(height));
  f.width = width;
  f.height = height;
  return f;
}

}  // namespace oc
