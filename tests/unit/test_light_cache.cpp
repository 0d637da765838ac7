// The light cache (render/light_cache_build.h): the stratified and the exact caches against a
// closed form and against a cache of many more samples, the stratified points' nets, the
// progressive levels, determinism, the renderer's own build against the off-renderer one, the
// deferred renderer (shadow rays until a cache is installed), cancellation and supersession.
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
#include "render/light_points.h"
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

std::vector<float> cache_of(const Octree& t, const Scene& s, uint32_t seed = 1,
                            LightCacheMethod method = LightCacheMethod::Stratified) {
  LightCacheReport report;
  LightCacheControl ctl;
  ctl.method = method;
  std::optional<std::vector<float>> c = compute_light_cache_on_cpu(t, s, seed, ctl, report);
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
// (1 - alpha)^(leaves above) / d^2, and both caches must match it within 1%.
TEST(LightCache, SolidCubeUnderALightAboveIsItsColumnCount) {
  BuildOptions o;
  o.resolution = 1.0 / 8.0;
  o.fill = Fill::Solid;
  const Octree t = build_octree(make_box(Vec3(-0.5f, -0.5f, -0.5f), Vec3(0.5f, 0.5f, 0.5f)), o);
  Scene s = cache_scene(16);
  s.ground = false;
  s.sphere = false;
  s.light_position = Vec3(0.0f, 50.0f, 0.0f);
  s.light_radius = 0.01f;
  uint32_t y_max = 0;
  for (uint64_t code : t.leaf_codes) {
    uint32_t x, y, z;
    morton_decode(code, x, y, z);
    y_max = std::max(y_max, y);
  }
  for (LightCacheMethod m : {LightCacheMethod::Stratified, LightCacheMethod::Exact}) {
    const std::vector<float> c = cache_of(t, s, 1, m);
    ASSERT_EQ(c.size(), t.header.leaf_count);
    for (uint32_t i = 0; i < t.header.leaf_count; ++i) {
      uint32_t cell[3];
      morton_decode(t.leaf_codes[i], cell[0], cell[1], cell[2]);
      const Vec3 x = leaf_center(t.header, cell);
      const Vec3 d = s.light_position - x;
      const double expected = std::pow(1.0 - s.alpha, double(y_max - cell[1])) / dot(d, d);
      EXPECT_NEAR(c[i] / expected, 1.0, 0.01) << "leaf " << i << " y " << cell[1];
    }
  }
}

// Any 2^m consecutive points from the start, shifted by any bits, are a (0, m, 2)-net: every
// elementary box of area 2^-m of the unit square ([a 2^-j, (a + 1) 2^-j) x [b 2^-(m-j), ...))
// holds exactly one of them; and each point is uniform on the sphere over the shifts (the mean
// of z and of z^2 over 4096 random shifts are 0 and 1/3).
TEST(LightPoints, PrefixesAreNetsAndEachPointIsUniform) {
  Rng rng = Rng::for_sample(11, 0, 0);
  for (int trial = 0; trial < 20; ++trial) {
    const uint32_t s1 = rng.next_u32(), s2 = rng.next_u32();
    for (uint32_t m = 0; m <= 6; ++m) {
      const uint32_t n = 1u << m;
      for (uint32_t j = 0; j <= m; ++j) {
        std::vector<int> hits(n, 0);
        for (uint32_t k = 0; k < n; ++k) {
          // The top j bits of u1 and the top m - j of u2 (none: 0; a shift by 32 is undefined).
          const uint32_t a = j == 0 ? 0u : (reverse_bits(k) ^ s1) >> (32 - j);
          const uint32_t b = j == m ? 0u : (sobol_second(k) ^ s2) >> (32 - (m - j));
          ++hits[(a << (m - j)) | b];
        }
        for (uint32_t box = 0; box < n; ++box)
          ASSERT_EQ(hits[box], 1) << "m " << m << " j " << j << " box " << box;
      }
    }
  }
  for (uint32_t k : {0u, 1u, 5u, 63u}) {
    double mz = 0.0, mz2 = 0.0, mx = 0.0;
    const int n = 4096;
    for (int i = 0; i < n; ++i) {
      const Vec3 p = light_point(Vec3(0, 0, 0), 1.0f, k, rng.next_u32(), rng.next_u32());
      EXPECT_NEAR(double(dot(p, p)), 1.0, 1e-5);
      mz += p.z / n;
      mz2 += double(p.z) * p.z / n;
      mx += p.x / n;
    }
    EXPECT_NEAR(mz, 0.0, 0.04) << k;  // 4.5 standard errors (sqrt(1/3 / 4096) = 0.009)
    EXPECT_NEAR(mx, 0.0, 0.04) << k;
    EXPECT_NEAR(mz2, 1.0 / 3.0, 0.03) << k;
  }
}

// The caches of K = 64 samples a leaf on the bunny, against the exact cache of 1024 (another
// seed): their only error is Monte Carlo noise (and the stratified cache's cutoff, at most
// 1e-5), small but not zero, and the stratified points' is smaller than the random ones'. The
// progressive levels (1, 4, 16 points a leaf) have less error at each level.
TEST(LightCache, BunnyErrorAgainstManyMoreSamples) {
  for (Fill fill : {Fill::Shell, Fill::Solid}) {
    const Octree& t = bunny(0.04, fill);
    const std::vector<float> ref = cache_of(t, cache_scene(1024), 7, LightCacheMethod::Exact);
    const double e_exact =
        cache_relmse(cache_of(t, cache_scene(64), 1, LightCacheMethod::Exact), ref);
    double previous = 1e30;
    for (uint32_t k : {1u, 4u, 16u, 64u}) {
      const double e = cache_relmse(cache_of(t, cache_scene(k)), ref);
      std::printf("[ info     ] r 0.04 %s: stratified K=%u relMSE %.3e\n", fill_name(fill), k, e);
      EXPECT_LT(e, previous) << fill_name(fill) << " K " << k;
      EXPECT_GT(e, 0.0);
      previous = e;
    }
    std::printf("[ info     ] r 0.04 %s: exact K=64 relMSE %.3e\n", fill_name(fill), e_exact);
    EXPECT_LT(e_exact, 0.01) << fill_name(fill);
    EXPECT_GT(e_exact, 0.0);
    EXPECT_LT(previous, e_exact) << fill_name(fill) << ": stratified K=64 against exact K=64";
  }
}

// A progressive build hands out its levels (1, 4, 16 points a leaf for K = 64), each the very
// cache of that many points made at once, and its result is the one-shot cache's bits.
TEST(LightCache, ProgressiveLevelsAreTheOneShotCaches) {
  const Octree& t = bunny(0.04, Fill::Shell);
  const Scene s = cache_scene(64);
  std::vector<uint32_t> seen;
  std::vector<std::vector<float>> levels;
  LightCacheReport report;
  const std::optional<std::vector<float>> last = compute_light_cache_on_cpu(
      t, s, 3, LightCacheControl{}, report, [&](const std::vector<float>& cache, uint32_t k) {
        seen.push_back(k);
        levels.push_back(cache);
      });
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(seen, (std::vector<uint32_t>{1, 4, 16}));
  EXPECT_EQ(light_cache_levels(64), (std::vector<uint32_t>{1, 4, 16, 64}));
  EXPECT_EQ(light_cache_levels(1), (std::vector<uint32_t>{1}));
  EXPECT_EQ(light_cache_levels(20), (std::vector<uint32_t>{1, 4, 16, 20}));
  for (size_t i = 0; i < seen.size(); ++i)
    EXPECT_EQ(levels[i], cache_of(t, cache_scene(seen[i]), 3)) << "level " << seen[i];
  EXPECT_EQ(*last, cache_of(t, s, 3));
  EXPECT_NE(levels[0], *last);
}

TEST(LightCache, DeterministicAndSeedDependent) {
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

// A long build (the bunny at 0.02 solid, 4096 samples a leaf: tens of seconds) is
// superseded by a short one (16 samples a leaf): its result arrives in about the short one's own
// time, the long one's never.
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
  // How long the short cache takes on its own (on this thread, as the builder's arena does),
  // measured while the long one runs: the bound below scales with the machine and a sanitizer.
  const Clock::time_point a0 = Clock::now();
  const std::vector<float> fast_alone = cache_of(*tree, fast, 1);
  const double alone = std::chrono::duration<double>(Clock::now() - a0).count();
  const Clock::time_point t0 = Clock::now();
  thread.start(LightCacheRequest{tree, fast, 1});
  // The levels (1, 4 points a leaf, then 16) come in order, the newest replacing one not polled.
  std::optional<LightCacheResult> r;
  uint32_t last_level = 0;
  while (Clock::now() - t0 < std::chrono::seconds(20)) {
    if ((r = thread.poll())) {
      EXPECT_GT(r->samples, last_level);
      last_level = r->samples;
      if (r->final) break;
      EXPECT_TRUE(r->samples == 1 || r->samples == 4) << r->samples;
      EXPECT_TRUE(thread.busy());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->final);
  EXPECT_EQ(r->samples, 16u);
  const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
  // The long build (256 times the points) is dropped at once: the short one lands in about its
  // own time, far under the long one's.
  EXPECT_LT(waited, 3.0 * alone + 1.0) << "the short cache alone took " << alone << " s";
  EXPECT_TRUE(r->error.empty()) << r->error;
  EXPECT_NE(r->report.note.find("16 light samples"), std::string::npos) << r->report.note;
  EXPECT_TRUE(same_light_cache(r->scene, fast));
  EXPECT_EQ(r->cache, fast_alone);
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
}

}  // namespace
}  // namespace oc::test
