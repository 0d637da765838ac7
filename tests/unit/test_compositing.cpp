// Compositing closed forms (docs/method.md, section 3): n voxels give (1 - alpha)^n, equation 7's
// sum, the threshold's behaviour, and the two lighting estimators on a known column.
#include <gtest/gtest.h>

#include <cmath>

#include "render/integrator.h"
#include "render/kernels.h"
#include "test_helpers.h"

namespace oc {
namespace {

// A solid slab of 8 x 8 x 8 leaves at r = 0.125 (root = model box = [-0.5, 0.5]^3).
const Octree& cube() {
  static const Octree t = [] {
    BuildOptions o;
    o.resolution = 0.125;
    o.fill = Fill::Solid;
    return build_octree(test::make_box(Vec3(-1, -1, -1), Vec3(1, 1, 1)), o);
  }();
  return t;
}

RenderParams params_for(const Octree& t, float alpha, float threshold) {
  RenderParams p;
  p.tree = t.view();
  p.scene.alpha = alpha;
  p.scene.threshold = threshold;
  p.scene.light_radius = 0.0f;
  p.scene.sphere = false;
  p.scene.ground = false;
  p.scene.light_position = Vec3(0.0625f, 3.0f, 0.0625f);
  p.scene.light_intensity = Vec3(2.0f, 3.0f, 4.0f);
  return p;
}

TEST(Compositing, NVoxelsGiveOneMinusAlphaToTheN) {
  ASSERT_EQ(cube().header.leaf_count, 512u);
  for (float alpha : {0.1f, 0.35f, 0.9f}) {
    for (int n = 1; n <= 8; ++n) {
      // Along +x through the centres of a row, starting inside leaf (8 - n).
      const float x0 = -0.5f + 0.125f * float(8 - n) + 0.0625f;
      TransmittanceVisitor v{1.0f - alpha, 0.0f, ~0u};
      traverse(cube().view(), Ray{Vec3(x0 - 0.0625f * 0.5f, 0.0625f, 0.0625f), Vec3(1, 0, 0)}, 0.0f,
               INFINITY, v);
      EXPECT_NEAR(v.transmittance, std::pow(1.0 - alpha, n), 1e-6)
          << "alpha " << alpha << " n " << n;
    }
  }
}

TEST(Compositing, EquationSevenSum) {
  const float alpha = 0.35f;
  RenderParams p = params_for(cube(), alpha, 0.0f);
  // A light cache that sees the light unshadowed from every leaf: T / d^2 = 1 / d_i^2, so
  // c_i = albedo * I / d_i^2.
  std::vector<float> unshadowed(cube().header.leaf_count);
  for (uint32_t i = 0; i < unshadowed.size(); ++i) {
    Vec3d lo, hi;
    cube().leaf_box(i, lo, hi);
    const Vec3d c = (lo + hi) * 0.5, l(p.scene.light_position);
    unshadowed[i] = float(1.0 / dot(l - c, l - c));
  }
  p.light_cache = unshadowed.data();
  Rng rng{1};
  CompositeVisitor v{&p, &rng};
  const Ray ray{Vec3(0.0625f, 0.0625f, -2.0f), Vec3(0, 0, 1)};
  traverse(p.tree, ray, 0.0f, INFINITY, v);
  double expect[3] = {0, 0, 0};
  double T = 1.0;
  for (int i = 0; i < 8; ++i) {
    const double z = -0.5 + 0.125 * i + 0.0625;
    const double d2 = (3.0 - 0.0625) * (3.0 - 0.0625) + (z - 0.0625) * (z - 0.0625);
    for (int c = 0; c < 3; ++c) expect[c] += alpha * T * p.scene.light_intensity[c] / d2;
    T *= 1.0 - alpha;
  }
  EXPECT_NEAR(v.radiance.x, expect[0], 1e-5 * expect[0]);
  EXPECT_NEAR(v.radiance.y, expect[1], 1e-5 * expect[1]);
  EXPECT_NEAR(v.radiance.z, expect[2], 1e-5 * expect[2]);
  EXPECT_NEAR(v.transmittance, std::pow(1.0 - alpha, 8), 1e-6);
  EXPECT_FALSE(v.absorbed);
}

TEST(Compositing, ThresholdStopsTheRayOnceTransmittanceFallsBelowIt) {
  const float alpha = 0.35f;
  // (0.65)^3 = 0.274625, (0.65)^4 = 0.178506: a threshold of 0.2 stops at the fourth voxel.
  RenderParams p = params_for(cube(), alpha, 0.2f);
  std::vector<float> ones(cube().header.leaf_count, 1.0f);
  p.light_cache = ones.data();
  Rng rng{1};
  CompositeVisitor v{&p, &rng};
  int visited = 0;
  struct Counting {
    CompositeVisitor* inner;
    int* n;
    bool operator()(uint32_t l, float a, float b, const uint32_t* c) {
      ++*n;
      return (*inner)(l, a, b, c);
    }
  } counting{&v, &visited};
  traverse(p.tree, Ray{Vec3(0.0625f, 0.0625f, -2.0f), Vec3(0, 0, 1)}, 0.0f, INFINITY, counting);
  EXPECT_EQ(visited, 4);
  EXPECT_TRUE(v.absorbed);
  EXPECT_EQ(v.transmittance, 0.0f);
  // Threshold 0 never stops; a threshold below (1-alpha)^8 never triggers either.
  for (float th : {0.0f, 0.03f}) {
    RenderParams q = params_for(cube(), alpha, th);
    q.light_cache = ones.data();
    CompositeVisitor w{&q, &rng};
    traverse(q.tree, Ray{Vec3(0.0625f, 0.0625f, -2.0f), Vec3(0, 0, 1)}, 0.0f, INFINITY, w);
    EXPECT_FALSE(w.absorbed) << th;
    EXPECT_NEAR(w.transmittance, std::pow(1.0 - alpha, 8), 1e-6);
  }
}

TEST(Compositing, ShadowRaysCountTheVoxelsBetweenAVoxelAndTheLight) {
  const float alpha = 0.35f;
  RenderParams p = params_for(cube(), alpha, 0.0f);
  // Leaf centres in the column x = z = 0.0625: the voxel at row k (from the bottom) has
  // 7 - k voxels above it towards the light straight overhead.
  for (int k = 0; k < 8; ++k) {
    const Vec3 x(0.0625f, -0.5f + 0.125f * float(k) + 0.0625f, 0.0625f);
    // Find this voxel's index through a tiny traversal.
    uint32_t leaf = ~0u;
    struct Find {
      uint32_t* out;
      bool operator()(uint32_t l, float, float, const uint32_t*) {
        *out = l;
        return false;
      }
    } find{&leaf};
    traverse(p.tree, Ray{x, Vec3(0, 1, 0)}, 0.0f, 1e-3f, find);
    ASSERT_NE(leaf, ~0u);
    const float t = shadow_transmittance(p, x, p.scene.light_position, leaf);
    EXPECT_NEAR(t, std::pow(1.0 - alpha, 7 - k), 1e-6) << k;
  }
}

TEST(Compositing, LightCacheMatchesShadowRaysForAPointLight) {
  // With light radius 0 the cache's mean over light samples is exact: same image either way.
  const float alpha = 0.35f;
  RenderParams p = params_for(cube(), alpha, 0.0f);
  std::vector<float> cache(cube().header.leaf_count);
  p.scene.light_cache_samples = 100;  // two chunks
  std::vector<float> partial(cache.size() * light_cache_chunks(100));
  LightCachePartialKernel<false> k{p, cube().leaf_codes.data(), partial.data()};
  for (uint32_t i = 0; i < partial.size(); ++i) k(i);
  LightCacheReduceKernel red{partial.data(), 100, cache.data()};
  for (uint32_t i = 0; i < cache.size(); ++i) red(i);
  Rng r1{5}, r2{5};
  CompositeVisitor shadow{&p, &r1};
  RenderParams pc = p;
  pc.light_cache = cache.data();
  CompositeVisitor cached{&pc, &r2};
  const Ray ray{Vec3(-2.0f, 0.1f, 0.2f), Vec3(1.0f, 0.05f, -0.03f)};
  traverse(p.tree, ray, 0.0f, INFINITY, shadow);
  traverse(pc.tree, ray, 0.0f, INFINITY, cached);
  EXPECT_GT(shadow.radiance.x, 0.0f);
  EXPECT_NEAR(shadow.radiance.x, cached.radiance.x, 1e-6 * shadow.radiance.x);
  EXPECT_NEAR(shadow.radiance.z, cached.radiance.z, 1e-6 * shadow.radiance.z);
}

}  // namespace
}  // namespace oc
