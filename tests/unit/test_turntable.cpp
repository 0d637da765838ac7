// The turntable (app/turntable.h) and its output names (app/frame_pattern.h): frames orbit the
// target about the up axis at the start camera's distance and elevation, evenly spaced; bad
// patterns are refused with a message.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/frame_pattern.h"
#include "app/temporary_folder.h"
#include "app/turntable.h"
#include "base/check.h"

namespace oc {
namespace {

double elevation(const Camera& c) {  // height of the eye above the target along up
  const Vec3d u = Vec3d(c.up) / length(Vec3d(c.up));
  return dot(Vec3d(c.eye) - Vec3d(c.target), u);
}

TEST(Turntable, KeepsDistanceElevationTargetAndUp) {
  Camera start;
  start.eye = Vec3(0.3f, 0.45f, 2.1f);
  start.target = Vec3(0.05f, 0.1f, -0.02f);
  start.up = Vec3(0.0f, 2.0f, 0.0f);  // not unit length
  const double d0 = length(Vec3d(start.eye) - Vec3d(start.target));
  const int n = 36;
  for (int k = 0; k < n; ++k) {
    const Camera c = turntable_frame(start, k, n);
    EXPECT_NEAR(length(Vec3d(c.eye) - Vec3d(c.target)), d0, 1e-6) << k;
    EXPECT_NEAR(elevation(c), elevation(start), 1e-6) << k;
    Camera same_eye = start;
    same_eye.eye = c.eye;
    EXPECT_TRUE(c == same_eye) << k;  // only the eye moves
  }
  EXPECT_TRUE(turntable_frame(start, 0, n) == start);  // frame 0 is the start camera exactly
}

TEST(Turntable, QuarterTurnsAboutY) {
  Camera start;
  start.eye = Vec3(0.0f, 0.5f, 2.0f);
  start.target = Vec3(0.0f, 0.0f, 0.0f);
  // Right-handed about +y: +z goes to +x after a quarter turn.
  const Camera q1 = turntable_frame(start, 1, 4), q2 = turntable_frame(start, 2, 4),
               q3 = turntable_frame(start, 3, 4);
  EXPECT_NEAR(q1.eye.x, 2.0f, 1e-6f);
  EXPECT_NEAR(q1.eye.z, 0.0f, 1e-6f);
  EXPECT_NEAR(q2.eye.x, 0.0f, 1e-6f);
  EXPECT_NEAR(q2.eye.z, -2.0f, 1e-6f);
  EXPECT_NEAR(q3.eye.x, -2.0f, 1e-6f);
  EXPECT_NEAR(q3.eye.z, 0.0f, 1e-6f);
  for (const Camera& c : {q1, q2, q3}) EXPECT_FLOAT_EQ(c.eye.y, 0.5f);
  // A full turn is the start again (to rounding); a tilted up axis orbits about itself.
  const Camera full = turntable_camera(start, 2.0 * M_PI);
  EXPECT_NEAR(full.eye.x, start.eye.x, 1e-6f);
  EXPECT_NEAR(full.eye.z, start.eye.z, 1e-6f);
  Camera tilted = start;
  tilted.up = Vec3(0.0f, 1.0f, 1.0f);
  const Camera t = turntable_camera(tilted, 1.0);
  EXPECT_NEAR(elevation(t), elevation(tilted), 1e-6);
}

TEST(FramePattern, NumbersAndVideo) {
  const FramePattern p = parse_frame_pattern("frames/%04d.png");
  EXPECT_FALSE(p.video);
  EXPECT_EQ(frame_path(p, 0), "frames/0000.png");
  EXPECT_EQ(frame_path(p, 123), "frames/0123.png");
  EXPECT_EQ(frame_path(p, 123456), "frames/123456.png");
  EXPECT_EQ(frame_path(parse_frame_pattern("a%d.exr"), 7), "a7.exr");
  EXPECT_EQ(frame_path(parse_frame_pattern("100%%-%03d.pfm"), 5), "100%-005.pfm");
  EXPECT_TRUE(parse_frame_pattern("turn.MP4").video);
}

TEST(FramePattern, BadPatternsAreRefused) {
  for (const char* bad : {"frames/x.png", "a%d%d.png", "a%s.png", "a%5d.png", "a%0d.png",
                          "a%04d.jpg", "a%04d", "a%", "a%012d.png", "take%d/a.png"})
    EXPECT_THROW(parse_frame_pattern(bad), Error) << bad;
  try {
    parse_frame_pattern("frames/x.png");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("%04d"), std::string::npos) << e.what();
  }
  try {  // each frame in its own folder would be made and checked only after frame 0 rendered
    parse_frame_pattern("take%d/a.png");
    ADD_FAILURE() << "a frame number in a folder name was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("in the file name"), std::string::npos) << e.what();
  }
}

TEST(FramePattern, FindOnPath) {
  EXPECT_FALSE(find_on_path("sh").empty());
  EXPECT_TRUE(find_on_path("octocloud-no-such-program-xyz").empty());
}

TEST(TemporaryFolder, IsNewAndGoesWithWhatItHolds) {
  std::string path;
  {
    const TemporaryFolder a("oc-tt"), b("oc-tt");
    path = a.path();
    EXPECT_NE(a.path(), b.path());
    EXPECT_TRUE(std::filesystem::is_directory(path));
    EXPECT_TRUE(std::filesystem::is_empty(path));
    std::filesystem::create_directories(path + "/sub");
    std::ofstream(path + "/sub/000000.png") << "x";
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace oc
