// The light cache (render/light_cache_build.h): the exact cache against a closed form and against
// a cache of many more samples, determinism, the renderer's own build against the off-renderer one,
// the deferred renderer (shadow rays until a cache is installed), cancellation.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

#include "app/render_job.h"
#include "app/viewer_core/light_cache_thread.h"
#include "octree/build.h"
#include "render/light_cache_host.h"
#include "render/renderer.h"
#include "tests/unit/test_helpers.h"

namespace oc::test {
namespace {

using Clock = std::chrono::steady_clock;

// The error measure of BENCHMARKS.md ("Light cache"): per-leaf squared error over the squared
// reference, with a floor of (0.1 mean)^2 so that leaves in deep shadow do not dominate.
double cache_relmse(const std::vector<float>& c, const std::vector<float>& ref) {
  EXPECT_EQ(c.size(), ref.size());
  double mean = 0.0;
  for (float r : ref) mean += r;
  mean /= double(ref.size());
  double sum = 0.0;
  for (size_t i = 0; i < c.size(); ++i) {
    const double d = double(c[i]) - double(ref[i]);
    sum += d * d / (double(ref[i]) * double(ref[i]) + 0.01 * mean * mean);
  }
  return sum / double(c.size());
}

Scene cache_scene(uint32_t samples) {
  RenderJob job;
  load_scene_file(asset("scenes/bunny.json"), job);
  Scene s = job.scene;
  s.estimator = LightEstimator::LightCache;
  s.light_cache_samples = samples;
  return s;
}

std::vector<float> cache_of(const Octree& t, const Scene& s, uint32_t seed = 1) {
  LightCacheReport report;
  std::optional<std::vector<float>> c =
      compute_light_cache_on_cpu(t, s, seed, LightCacheControl{}, report);
  EXPECT_TRUE(c.has_value());
  EXPECT_NE(report.note.find(std::to_string(s.light_cache_samples) + " light samples"),
            std::string::npos)
      << report.note;
  return c ? *c : std::vector<float>();
}

const Octree& bunny(double r, Fill fill) {
  static std::map<std::pair<double, int>, Octree> trees;
  auto key = std::make_pair(r, int(fill));
  auto it = trees.find(key);
  if (it != trees.end()) return it->second;
  BuildOptions o;
  o.resolution = r;
  o.fill = fill;
  return trees.emplace(key, build_octree(load_mesh(asset("bunny.obj")), o)).first->second;
}

// A solid cube of 8^3 leaves under a light far above its centre, of small radius: every segment
// to the light runs up its own column (lateral drift < 0.05 cells), so the exact value is
// (1 - alpha)^(leaves above) / d^2, and the exact cache must match it within 1%.
TEST(LightCacheExact, SolidCubeUnderALightAboveIsItsColumnCount) {
  BuildOptions o;
  o.resolution = 1.0 / 8.0;
  o.fill = Fill::Solid;
  const Octree t = build_octree(make_box(Vec3(-0.5f, -0.5f, -0.5f), Vec3(0.5f, 0.5f, 0.5f)), o);
  Scene s = cache_scene(16);
  s.ground = false;
  s.sphere = false;
  s.light_position = Vec3(0.0f, 50.0f, 0.0f);
  s.light_radius = 0.01f;
  const std::vector<float> c = cache_of(t, s, 1);
  ASSERT_EQ(c.size(), t.header.leaf_count);
  uint32_t y_max = 0;
  for (uint64_t code : t.leaf_codes) {
    uint32_t x, y, z;
    morton_decode(code, x, y, z);
    y_max = std::max(y_max, y);
  }
  for (uint32_t i = 0; i < t.header.leaf_count; ++i) {
    uint32_t cell[3];
    morton_decode(t.leaf_codes[i], cell[0], cell[1], cell[2]);
    const Vec3 x = leaf_center(t.header, cell);
    const Vec3 d = s.light_position - x;
    const double expected = std::pow(1.0 - s.alpha, double(y_max - cell[1])) / dot(d, d);
    EXPECT_NEAR(c[i] / expected, 1.0, 0.01) << "leaf " << i << " y " << cell[1];
  }
}

// The exact cache of K = 64 samples a leaf on the bunny, against the exact cache of 1024 (another
// seed): its only error is Monte Carlo noise, small (BENCHMARKS.md, "Light cache") but not zero.
TEST(LightCacheExact, BunnyErrorAgainstManyMoreSamples) {
  for (Fill fill : {Fill::Shell, Fill::Solid}) {
    const Octree& t = bunny(0.04, fill);
    const std::vector<float> ref = cache_of(t, cache_scene(1024), 7);
    const std::vector<float> exact64 = cache_of(t, cache_scene(64));
    const double e_exact = cache_relmse(exact64, ref);
    std::printf("[ info     ] r 0.04 %s: exact K=64 relMSE %.3e\n", fill_name(fill), e_exact);
    EXPECT_LT(e_exact, 0.01) << fill_name(fill);
    EXPECT_GT(e_exact, 0.0);
  }
}

TEST(LightCacheExact, DeterministicAndSeedDependent) {
  const Octree& t = bunny(0.04, Fill::Shell);
  const Scene s = cache_scene(16);
  const std::vector<float> a = cache_of(t, s, 3), b = cache_of(t, s, 3), c = cache_of(t, s, 4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

struct Frame {
  RenderJob job;
  Octree tree;
};

Frame small_frame() {
  Frame f;
  load_scene_file(asset("scenes/bunny.json"), f.job);
  f.job.frame.width = 48;
  f.job.frame.height = 36;
  f.job.scene.estimator = LightEstimator::LightCache;
  f.tree = bunny(0.04, Fill::Shell);
  return f;
}

std::vector<float> image(Renderer& r, uint32_t spp) {
  r.render_pass(spp);
  std::vector<float> out;
  r.film().read_mean(out);
  return out;
}

// The renderer's own build (all cores) and the off-renderer one (its own arena of all cores but
// one) give the same bits.
TEST(LightCacheRenderer, OwnBuildEqualsOffRendererBuild) {
  Frame f = small_frame();
  auto r = make_cpu_renderer();
  r->set_octree(f.tree);
  r->set_frame(f.job.scene, f.job.camera, f.job.frame);
  r->prepare_light_cache();
  std::vector<float> own;
  r->read_light_cache(own);
  EXPECT_EQ(own, cache_of(f.tree, f.job.scene, f.job.frame.seed));
}

// Deferred: the passes render with shadow rays (the very image of the shadow-ray estimator)
// until a cache is installed; then the very image of the renderer that built it itself.
TEST(LightCacheRenderer, DeferredRendersShadowRaysUntilTheCacheArrives) {
  Frame f = small_frame();
  auto deferred = make_cpu_renderer();
  deferred->set_light_cache_deferred(true);
  deferred->set_octree(f.tree);
  deferred->set_frame(f.job.scene, f.job.camera, f.job.frame);
  EXPECT_TRUE(deferred->light_cache_wanted());
  const std::vector<float> before = image(*deferred, 2);
  EXPECT_EQ(deferred->stats().light_cache_builds, 0u);

  Scene shadow = f.job.scene;
  shadow.estimator = LightEstimator::ShadowRays;
  auto plain = make_cpu_renderer();
  plain->set_octree(f.tree);
  plain->set_frame(shadow, f.job.camera, f.job.frame);
  EXPECT_EQ(before, image(*plain, 2));

  // A cache for another light is refused and changes nothing.
  Scene other = f.job.scene;
  other.light_position = other.light_position + Vec3(0.1f, 0.0f, 0.0f);
  const std::vector<float> wrong = cache_of(f.tree, other, f.job.frame.seed);
  EXPECT_FALSE(deferred->set_light_cache(wrong, other, LightCacheReport{}, 0.0));
  EXPECT_EQ(deferred->samples_done(), 2u);
  EXPECT_TRUE(deferred->light_cache_wanted());

  const std::vector<float> right = cache_of(f.tree, f.job.scene, f.job.frame.seed);
  EXPECT_TRUE(deferred->set_light_cache(right, f.job.scene, LightCacheReport{}, 0.0));
  EXPECT_FALSE(deferred->light_cache_wanted());
  EXPECT_EQ(deferred->samples_done(), 0u);  // a new accumulation with the cache
  auto own = make_cpu_renderer();
  own->set_octree(f.tree);
  own->set_frame(f.job.scene, f.job.camera, f.job.frame);
  EXPECT_EQ(image(*deferred, 2), image(*own, 2));
}

TEST(LightCacheCancel, RaisedFlagStopsTheBuildAtOnce) {
  const Octree& t = bunny(0.02, Fill::Solid);
  std::atomic<bool> cancel{true};
  LightCacheControl ctl;
  ctl.cancel = &cancel;
  LightCacheReport report;
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(compute_light_cache_on_cpu(t, cache_scene(4096), 1, ctl, report).has_value());
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
}

// A long exact build (the bunny at 0.02 solid, 4096 samples a leaf: tens of seconds) is
// superseded by a short one (16 samples a leaf): its result arrives within seconds, the long one
// never.
TEST(LightCacheCancel, NewerRequestSupersedesTheRunningOne) {
  auto tree = std::make_shared<const Octree>(bunny(0.02, Fill::Solid));
  LightCacheThread thread;
  const Scene slow = cache_scene(4096);
  thread.start(LightCacheRequest{tree, slow, 1});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(thread.busy());
  const WaitStatus st = thread.status();
  EXPECT_TRUE(st.active());
  EXPECT_FALSE(st.text().empty());
  const Scene fast = cache_scene(16);
  const Clock::time_point t0 = Clock::now();
  thread.start(LightCacheRequest{tree, fast, 1});
  std::optional<LightCacheResult> r;
  while (!(r = thread.poll()) && Clock::now() - t0 < std::chrono::seconds(20))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(r.has_value());
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_LT(waited, 5.0);
  EXPECT_TRUE(r->error.empty()) << r->error;
  EXPECT_NE(r->report.note.find("16 light samples"), std::string::npos) << r->report.note;
  EXPECT_TRUE(same_light_cache(r->scene, fast));
  EXPECT_EQ(r->cache, cache_of(*tree, fast, 1));
  EXPECT_FALSE(thread.busy());
  // cancel() with nothing queued leaves it idle; a cancelled request delivers nothing.
  thread.start(LightCacheRequest{tree, slow, 1});
  thread.cancel();
  const Clock::time_point t1 = Clock::now();
  while (thread.busy() && Clock::now() - t1 < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_FALSE(thread.busy());
  EXPECT_FALSE(thread.poll().has_value());
}

TEST(WaitStatusText, ShowsWhatAndPercent) {
  EXPECT_EQ(WaitStatus{}.text(), "");
  EXPECT_EQ((WaitStatus{"making the light cache", 0.421f}.text()), "making the light cache 42%");
  EXPECT_EQ((WaitStatus{"loading mesh", -1.0f}.text()), "loading mesh");
  EXPECT_EQ(combine(WaitStatus{"building octree", 0.5f}, WaitStatus{}).text(),
            "building octree 50%");
}

}  // namespace
}  // namespace oc::test
