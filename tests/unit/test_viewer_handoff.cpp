// The viewer's hand-off logic without a window (app/viewer_core): the scene file of a shown
// view reads back to the same RenderJob, bookmarks, the recent-models file, toasts, and the
// screenshot folder made at start.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "app/render_job.h"
#include "app/temporary_folder.h"
#include "app/viewer_core/bookmarks.h"
#include "app/viewer_core/recent_models.h"
#include "app/viewer_core/scene_snapshot.h"
#include "app/viewer_core/screenshot.h"
#include "app/viewer_core/toasts.h"
#include "base/check.h"

namespace oc {
namespace {

ShownView odd_view() {
  ShownView v;
  v.model = "/models/bunny.obj";
  v.resolution = 0.0123;
  v.fill = Fill::Solid;
  v.scene.model = CloudModel::Physical;
  v.scene.sigma_t = 17.25f;
  v.scene.g = 0.85f;
  v.scene.density = Density::Coverage;
  v.scene.estimator = LightEstimator::LightCache;
  v.scene.light_position = Vec3(1.0f / 3.0f, 2.5f, -0.7f);
  v.camera.eye = Vec3(0.123456789f, 0.3f, 1.9f);
  v.camera.fov_y_deg = 37.5f;
  v.frame.width = 333;
  v.frame.height = 222;
  v.frame.seed = 99;
  v.spp = 48;
  v.exposure = 1.25f;
  return v;
}

TEST(ViewerHandoff, SavedSceneReadsBackToTheShownJob) {
  const TemporaryFolder scratch("oc-handoff");
  const std::string& dir = scratch.path();
  const RenderJob a = shown_job(odd_view());
  EXPECT_TRUE(a.light_cache_forced);  // the CLI must not switch the view's cache off
  EXPECT_TRUE(a.build.coverage);
  const std::string path = save_scene_file(dir, a, std::time_t(1700000000));
  EXPECT_EQ(std::filesystem::path(path).parent_path(), std::filesystem::path(dir));
  EXPECT_NE(path.find("-48spp.json"), std::string::npos) << path;
  RenderJob b;
  load_scene_file(path, b);
  EXPECT_EQ(b.model, a.model);
  EXPECT_EQ(b.build.resolution, 0.0123);  // the same double as --res 0.0123
  EXPECT_EQ(b.build.fill, Fill::Solid);
  EXPECT_EQ(b.build.coverage, true);
  EXPECT_TRUE(b.scene == a.scene);
  EXPECT_TRUE(b.camera == a.camera);
  EXPECT_TRUE(b.frame == a.frame);
  EXPECT_EQ(b.spp, 48u);
  EXPECT_EQ(b.exposure, 1.25f);
  EXPECT_TRUE(b.light_cache_forced);
  // A second save in the same second gets its own name.
  const std::string second = save_scene_file(dir, a, std::time_t(1700000000));
  EXPECT_NE(second, path);
  // The command names this executable's folder, the scene and the spp.
  const std::string cmd = reproduce_command(path, a, dir + "/x.png");
  EXPECT_NE(cmd.find(" render --scene '" + path + "' --spp 48 --out '"), std::string::npos) << cmd;
}

// A volume's build choices (the grid, the cutoff, the units, the interpolation) go into the saved
// scene and read back: the CLI builds the viewer's octree.
TEST(ViewerHandoff, SavedVolumeSceneKeepsTheBuildChoices) {
  const TemporaryFolder scratch("oc-handoff-volume");
  ShownView v = odd_view();
  v.model = "/volumes/smoke.vdb";
  v.volume = VolumeChoices{"smoke", 0.125, true, Interpolation::Linear};
  const RenderJob a = shown_job(v);
  const std::string path = save_scene_file(scratch.path(), a, std::time_t(1700000000));
  RenderJob b;
  load_scene_file(path, b);
  EXPECT_EQ(b.build.grid_name, "smoke");
  EXPECT_EQ(b.build.density_cutoff, 0.125);
  EXPECT_TRUE(b.build.keep_units);
  EXPECT_EQ(b.build.interpolation, Interpolation::Linear);
  EXPECT_EQ(b.build.resolution, 0.0123);
}

TEST(ViewerHandoff, ShadowRayViewsLeaveTheEstimatorChoice) {
  ShownView v = odd_view();
  v.scene.estimator = LightEstimator::ShadowRays;
  EXPECT_FALSE(shown_job(v).light_cache_forced);
}

TEST(ViewerHandoff, Bookmarks) {
  CameraBookmarks b;
  EXPECT_FALSE(b.has(0));
  EXPECT_FALSE(b.recall(2).has_value());
  Camera c;
  c.eye = Vec3(1.0f, 2.0f, 3.0f);
  b.save(2, c);
  ASSERT_TRUE(b.recall(2).has_value());
  EXPECT_TRUE(*b.recall(2) == c);
  b.save(9, c);  // out of range: ignored
  b.save(-1, c);
  EXPECT_FALSE(b.recall(9).has_value());
  EXPECT_FALSE(b.has(0));
}

TEST(ViewerHandoff, RecentModelsFileKeepsTheLastFew) {
  const TemporaryFolder scratch("oc-handoff");
  const std::string& dir = scratch.path();
  const std::string file = dir + "/state/octocloud/recent-models";
  {
    RecentModels r(file);
    EXPECT_TRUE(r.paths().empty());
    for (int k = 0; k < 12; ++k) EXPECT_EQ(r.add("/m/" + std::to_string(k) + ".obj"), "");
    EXPECT_EQ(r.add("/m/5.obj"), "");  // again: moves to the front, no duplicate
    ASSERT_EQ(r.paths().size(), RecentModels::kMax);
    EXPECT_EQ(r.paths()[0], "/m/5.obj");
    EXPECT_EQ(r.paths()[1], "/m/11.obj");
  }
  RecentModels again(file);  // read back from the file
  ASSERT_EQ(again.paths().size(), RecentModels::kMax);
  EXPECT_EQ(again.paths()[0], "/m/5.obj");
  // A relative path is kept absolute.
  RecentModels mem("");
  mem.add("rel/x.obj");
  EXPECT_EQ(mem.paths()[0][0], '/');
  // XDG_STATE_HOME first.
  setenv("XDG_STATE_HOME", (dir + "/xdg").c_str(), 1);
  EXPECT_EQ(RecentModels::default_file(), dir + "/xdg/octocloud/recent-models");
  unsetenv("XDG_STATE_HOME");
}

TEST(ViewerHandoff, ToastsExpireErrorsStay) {
  Toasts t;
  const Toasts::Clock::time_point now = Toasts::Clock::now();
  t.info("saved a.png", now);
  t.error("model failed", now);
  EXPECT_EQ(t.shown(now).size(), 2u);
  const auto later = now + std::chrono::seconds(int(Toasts::kSeconds) + 1);
  ASSERT_EQ(t.shown(later).size(), 1u);
  EXPECT_TRUE(t.shown(later)[0].error);
  t.dismiss_errors();
  EXPECT_TRUE(t.shown(later).empty());
  for (int k = 0; k < 10; ++k) t.info("x", later);
  EXPECT_EQ(t.shown(later).size(), Toasts::kMax);
}

TEST(ViewerHandoff, ScreenshotFolderIsCreatedOrRefused) {
  const TemporaryFolder scratch("oc-handoff");
  const std::string& dir = scratch.path();
  EXPECT_TRUE(prepare_screenshot_dir(dir + "/a/b"));
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/a/b"));
  EXPECT_FALSE(prepare_screenshot_dir(dir + "/a/b"));  // already there
  std::ofstream(dir + "/file") << "x";
  EXPECT_THROW(prepare_screenshot_dir(dir + "/file"), Error);
  EXPECT_THROW(prepare_screenshot_dir(dir + "/file/sub"), Error);
}

}  // namespace
}  // namespace oc
