// The viewer's camera math (app/viewer_core/orbit_camera.h, app/viewer/camera_gl.h): orbit, pan,
// dolly and framing keep the path tracer's camera valid and move it as the mouse says, zero moves
// change nothing bit for bit, and the GL matrices put every pixel's ray on that pixel's centre.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "app/viewer_core/orbit_camera.h"
#include "render/camera.h"

#if __has_include(<glm/glm.hpp>)
#include "app/viewer/camera_gl.h"
#define OC_TEST_HAVE_GLM 1
#endif

namespace oc {
namespace {

Camera bunny_camera() {
  Camera c;
  c.eye = Vec3(0.0f, 0.25f, 2.3f);
  c.target = Vec3(0.0f, -0.08f, 0.0f);
  c.up = Vec3(0.0f, 1.0f, 0.0f);
  c.fov_y_deg = 38.0f;
  return c;
}

bool same_vec3(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

bool bitwise_equal(const Camera& a, const Camera& b) {
  return std::memcmp(&a, &b, sizeof(Camera)) == 0;
}

double dist(const Vec3& a, const Vec3& b) {
  return length(Vec3d(a) - Vec3d(b));
}

// Pixel coordinates (x from the left, y from the top, continuous: pixel i spans [i, i+1]) of a
// world point, by render/camera.h's convention, inverted.
void project(const Camera& c, int w, int h, const Vec3d& p, double& x, double& y) {
  const CameraBasis b = camera_basis(c);
  const Vec3d d = p - Vec3d(c.eye);
  const double t = std::tan(double(c.fov_y_deg) * M_PI / 360.0);
  const double sx = dot(d, b.right) / dot(d, b.forward) / (t * w / h);
  const double sy = dot(d, b.up) / dot(d, b.forward) / t;
  x = (sx + 1.0) * 0.5 * w;
  y = (1.0 - sy) * 0.5 * h;
}

TEST(OrbitCamera, ZeroMovesReturnTheSameCameraBitForBit) {
  const Camera c = bunny_camera();
  EXPECT_TRUE(bitwise_equal(orbit(c, 0.0, 0.0), c));
  EXPECT_TRUE(bitwise_equal(pan(c, 0.0, 0.0, 360), c));
  EXPECT_TRUE(bitwise_equal(dolly(c, 0.0), c));
}

TEST(OrbitCamera, BasisMatchesMakeCameraFrame) {
  const Camera c = bunny_camera();
  const CameraBasis b = camera_basis(c);
  const CameraFrame f = make_camera_frame(c, 640, 480);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.forward[k], f.forward[k], 1e-6);
    EXPECT_NEAR(b.right[k], f.right[k], 1e-6);
    EXPECT_NEAR(b.up[k], f.up[k], 1e-6);
  }
}

TEST(OrbitCamera, OrbitKeepsTargetAndDistanceAndFullTurnReturns) {
  const Camera c = bunny_camera();
  const double d0 = dist(c.eye, c.target);
  Camera o = c;
  for (int i = 0; i < 12; ++i) {
    o = orbit(o, 2.0 * M_PI / 12.0, 0.0);
    EXPECT_NEAR(dist(o.eye, o.target), d0, 1e-5);
    EXPECT_TRUE(same_vec3(o.target, c.target));
  }
  EXPECT_NEAR(dist(o.eye, c.eye), 0.0, 1e-4);
  // Pitch there and back.
  const Camera p = orbit(orbit(c, 0.0, 0.4), 0.0, -0.4);
  EXPECT_NEAR(dist(p.eye, c.eye), 0.0, 1e-5);
}

TEST(OrbitCamera, OrbitDirections) {
  const Camera c = bunny_camera();
  const CameraBasis b = camera_basis(c);
  // Positive yaw moves the eye towards the camera's right.
  const Camera y = orbit(c, 0.1, 0.0);
  EXPECT_GT(dot(Vec3d(y.eye) - Vec3d(c.eye), b.right), 0.1);
  EXPECT_NEAR(y.eye.y, c.eye.y, 1e-6);  // yaw about up keeps the height
  // Positive pitch raises the eye.
  const Camera p = orbit(c, 0.0, 0.2);
  EXPECT_GT(p.eye.y, c.eye.y + 0.1f);
}

TEST(OrbitCamera, PitchIsClampedAwayFromThePoles) {
  const Camera c = bunny_camera();
  for (double pitch : {10.0, -10.0, M_PI, -M_PI}) {
    const Camera p = orbit(c, 0.3, pitch);
    const CameraBasis b = camera_basis(p);
    const Vec3d up = normalize(Vec3d(p.up));
    const double polar = std::acos(std::clamp(dot(-b.forward, up), -1.0, 1.0));
    EXPECT_GE(polar, kMinPolar * 0.99) << pitch;
    EXPECT_LE(polar, M_PI - kMinPolar * 0.99) << pitch;
    const CameraFrame f = make_camera_frame(p, 64, 48);
    EXPECT_TRUE(std::isfinite(f.right.x) && std::isfinite(f.right.y) && std::isfinite(f.right.z));
    EXPECT_NEAR(length(Vec3d(f.right)), 1.0, 1e-5);
  }
}

TEST(OrbitCamera, OrbitWorksWithATiltedUnnormalisedUp) {
  Camera c = bunny_camera();
  c.up = Vec3(0.3f, 2.0f, -0.1f);
  const double d0 = dist(c.eye, c.target);
  const Camera o = orbit(c, 0.7, -0.3);
  EXPECT_NEAR(dist(o.eye, o.target), d0, 1e-5);
  EXPECT_TRUE(same_vec3(o.up, c.up));
}

TEST(OrbitCamera, PanMovesTheTargetsImageByThePixelsDragged) {
  const Camera c = bunny_camera();
  const int w = 480, h = 360;
  const double dx = 37.0, dy = -21.0;
  const Camera p = pan(c, dx, dy, h);
  // Eye and target moved together: same view direction and distance.
  const CameraBasis b0 = camera_basis(c), b1 = camera_basis(p);
  EXPECT_NEAR(dot(b0.forward, b1.forward), 1.0, 1e-9);
  EXPECT_NEAR(b0.distance, b1.distance, 1e-5);
  double x, y;
  project(p, w, h, Vec3d(c.target), x, y);
  EXPECT_NEAR(x, w * 0.5 + dx, 0.02);
  EXPECT_NEAR(y, h * 0.5 + dy, 0.02);
}

TEST(OrbitCamera, DollyScalesTheDistanceAndClamps) {
  const Camera c = bunny_camera();
  const double d0 = dist(c.eye, c.target);
  const Camera in = dolly(c, 2.0);
  EXPECT_NEAR(dist(in.eye, in.target), d0 * 0.85 * 0.85, 1e-5);
  EXPECT_NEAR(dot(camera_basis(in).forward, camera_basis(c).forward), 1.0, 1e-9);
  const Camera out = dolly(in, -2.0);
  EXPECT_NEAR(dist(out.eye, c.eye), 0.0, 1e-5);
  const Camera close = dolly(c, 1e4);
  EXPECT_NEAR(dist(close.eye, close.target), kMinDistance, 1e-6);
  const Camera far = dolly(c, -1e4);
  EXPECT_NEAR(dist(far.eye, far.target), kMaxDistance, 1e-2);
}

TEST(OrbitCamera, FrameBoxPutsEveryCornerInsideTheImage) {
  for (double aspect : {0.5, 1.0, 4.0 / 3.0, 2.5}) {
    Camera c = bunny_camera();
    c = orbit(c, 0.6, 0.3);
    c = pan(c, 100.0, 50.0, 360);
    const Vec3d lo(-0.5, -0.48, -0.39), hi(0.5, 0.49, 0.38);
    const Camera f = frame_box(c, lo, hi, aspect);
    EXPECT_NEAR(dot(camera_basis(f).forward, camera_basis(c).forward), 1.0, 1e-6);  // view kept
    const int h = 400, w = int(std::lround(h * aspect));
    double min_margin = 1e9;
    for (int k = 0; k < 8; ++k) {
      const Vec3d p((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
      double x, y;
      project(f, w, h, p, x, y);
      EXPECT_GT(x, 0.0);
      EXPECT_LT(x, w);
      EXPECT_GT(y, 0.0);
      EXPECT_LT(y, h);
      min_margin = std::min({min_margin, x, w - x, y, h - y});
    }
    EXPECT_LT(min_margin, 0.25 * std::min(w, h)) << "framed far too loosely, aspect " << aspect;
  }
}

#if defined(OC_TEST_HAVE_GLM)
// The wireframe overlay's matrices against the path tracer's rays: a point on the ray through
// pixel (i, j)'s centre must land on that pixel's centre in GL window coordinates (y up).
TEST(OrbitCamera, GlMatricesPutEachPixelsRayOnItsCentre) {
  Camera tilted = bunny_camera();
  tilted = orbit(tilted, 1.1, 0.5);
  tilted.up = Vec3(0.2f, 1.0f, 0.1f);
  tilted.fov_y_deg = 65.0f;
  for (const Camera& c : {bunny_camera(), tilted}) {
    for (const auto& size : {std::pair<int, int>{480, 360}, {333, 517}, {1, 1}}) {
      const int w = size.first, h = size.second;
      const CameraFrame f = make_camera_frame(c, w, h);
      const glm::mat4 vp = view_projection(c, w, h);
      for (int j = 0; j < h; j += std::max(1, h / 7)) {
        for (int i = 0; i < w; i += std::max(1, w / 7)) {
          const Ray r = camera_ray(f, i, j, 0.5f, 0.5f);
          for (float t : {0.7f, 2.3f, 5.0f}) {
            const glm::vec4 p(r.o.x + t * r.d.x, r.o.y + t * r.d.y, r.o.z + t * r.d.z, 1.0f);
            const glm::vec4 clip = vp * p;
            ASSERT_GT(clip.w, 0.0f);
            const double x = (clip.x / clip.w + 1.0) * 0.5 * w;
            const double y_up = (clip.y / clip.w + 1.0) * 0.5 * h;
            EXPECT_NEAR(x, i + 0.5, 2e-3 * std::max(1, w / 100))
                << i << "," << j << " " << w << "x" << h;
            EXPECT_NEAR(y_up, h - (j + 0.5), 2e-3 * std::max(1, h / 100))
                << i << "," << j << " " << w << "x" << h;
          }
        }
      }
    }
  }
}
#endif

// Half the image's width of drag is a quarter turn, at any size.
TEST(OrbitCamera, HalfTheImageWidthIsNinetyDegrees) {
  for (double w : {320.0, 640.0, 1920.0})
    EXPECT_NEAR(0.5 * w * orbit_radians_per_unit(w), M_PI / 2.0, 1e-12) << w;
  EXPECT_GT(orbit_radians_per_unit(0.0), 0.0);  // a minimised window: finite, not a division by 0
  EXPECT_TRUE(std::isfinite(orbit_radians_per_unit(0.0)));
}

Camera light_view() {
  Camera c;
  c.eye = Vec3(0.3f, 0.4f, 2.2f);
  c.target = Vec3(0.0f, 0.05f, 0.0f);
  c.up = Vec3(0.0f, 1.0f, 0.0f);
  c.fov_y_deg = 40.0f;
  return c;
}

// The pinhole's projection: the target at the centre, a point on the upper edge of the field of
// view on the image's top row, one to the right on the right half.
TEST(LightDrag, ProjectToImageIsThePinholes) {
  const Camera c = light_view();
  double x = 0, y = 0;
  ASSERT_TRUE(project_to_image(c, c.target, 640, 480, x, y));
  EXPECT_NEAR(x, 320.0, 1e-3);
  EXPECT_NEAR(y, 240.0, 1e-3);
  const CameraBasis b = camera_basis(c);
  const double t = std::tan(20.0 * M_PI / 180.0);
  const Vec3d top = Vec3d(c.eye) + (b.forward + b.up * t) * 2.0;
  ASSERT_TRUE(project_to_image(c, Vec3(top), 640, 480, x, y));
  EXPECT_NEAR(y, 0.0, 1e-3);
  EXPECT_NEAR(x, 320.0, 1e-3);
  ASSERT_TRUE(project_to_image(c, Vec3(Vec3d(c.target) + b.right * 0.2), 640, 480, x, y));
  EXPECT_GT(x, 320.0);
  // Behind the camera: not in the image.
  EXPECT_FALSE(project_to_image(c, Vec3(Vec3d(c.eye) - b.forward), 640, 480, x, y));
}

// A drag to the right moves the light to the right in the image, whichever side of the target it
// is on; a drag up raises it; its distance to the target is kept; no move changes nothing.
TEST(LightDrag, TheLightFollowsTheMouse) {
  const Camera c = light_view();
  for (const Vec3 light : {Vec3(1.4f, 2.6f, 1.8f), Vec3(0.5f, 0.3f, -2.0f), Vec3(-1.0f, 0.2f, 0.9f),
                           Vec3(0.0f, 3.0f, 0.0f) /* straight above the target */}) {
    const double r0 = length(Vec3d(light) - Vec3d(c.target));
    const Vec3 same = orbit_light(c, light, 0.0, 0.0);
    EXPECT_EQ(std::memcmp(&same, &light, sizeof light), 0);
    const Vec3 right = orbit_light(c, light, 0.05, 0.0);
    EXPECT_NEAR(length(Vec3d(right) - Vec3d(c.target)), r0, 1e-5 * r0);
    const CameraBasis b = camera_basis(c);
    EXPECT_GT(dot(Vec3d(right) - Vec3d(light), b.right), 0.0) << light.x << " " << light.z;
    const Vec3 up = orbit_light(c, light, 0.0, 0.05);
    EXPECT_NEAR(length(Vec3d(up) - Vec3d(c.target)), r0, 1e-5 * r0);
    if (light.x != 0.0f || light.z != 0.0f)  // straight above is the top already
      EXPECT_GT(up.y, light.y);
    EXPECT_TRUE(std::isfinite(up.x) && std::isfinite(up.y) && std::isfinite(up.z));
  }
}

}  // namespace
}  // namespace oc
