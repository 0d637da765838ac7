// The compile-time field count behind the equality guards (base/field_count.h, used beside
// operator== of Scene, Camera and FrameSettings), and same_light_cache's split of Scene.
#include <gtest/gtest.h>

#include "base/field_count.h"
#include "base/file_extension.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace oc {
namespace {

enum class Colour { Red, Green };
struct Three {
  int a;
  float b = 1.0f;
  Vec3 c;
};
struct Five {
  bool flag = false;
  Colour colour = Colour::Green;
  Vec3 v{1, 2, 3};
  uint32_t n = 7;
  double d;
};
struct Empty {};

TEST(FieldCount, CountsTheFieldsOfAggregates) {
  static_assert(field_count<Three>() == 3);
  static_assert(field_count<Five>() == 5);
  static_assert(field_count<Empty>() == 0);
  // The guarded structs themselves (each guard in its .cpp asserts the same numbers).
  static_assert(field_count<Camera>() == 4);
  static_assert(field_count<FrameSettings>() == 8);
  static_assert(field_count<Scene>() == 26);
  SUCCEED();
}

TEST(SceneEquality, EveryFieldCountsAndTheCacheReadsOnlyItsOwn) {
  const Scene a;
  EXPECT_TRUE(a == Scene{});
  int changed = 0, cache_changed = 0;
  auto check = [&](auto&& edit, bool cache_reads_it) {
    Scene b = a;
    edit(b);
    changed += a != b;
    cache_changed += !same_light_cache(a, b);
    EXPECT_EQ(!same_light_cache(a, b), cache_reads_it);
  };
  check([](Scene& s) { s.sky.x += 0.1f; }, false);
  check([](Scene& s) { s.ground = !s.ground; }, true);
  check([](Scene& s) { s.ground_y += 0.1f; }, true);
  check([](Scene& s) { s.ground_albedo.y = 0.1f; }, false);
  check([](Scene& s) { s.light_position.z += 0.1f; }, true);
  check([](Scene& s) { s.light_intensity.x += 1.0f; }, false);
  check([](Scene& s) { s.light_radius *= 2.0f; }, true);
  check([](Scene& s) { s.sphere = !s.sphere; }, true);
  check([](Scene& s) { s.sphere_center.x += 0.1f; }, true);
  check([](Scene& s) { s.sphere_radius *= 2.0f; }, true);
  check([](Scene& s) { s.sphere_material = SphereMaterial::Mirror; }, false);
  check([](Scene& s) { s.sphere_ior = 1.33f; }, false);
  check([](Scene& s) { s.sphere_tint.z = 0.5f; }, false);
  check([](Scene& s) { s.alpha = 0.5f; }, true);
  check([](Scene& s) { s.cloud_albedo.x = 0.5f; }, false);
  check([](Scene& s) { s.threshold = 0.1f; }, true);
  check([](Scene& s) { s.estimator = LightEstimator::LightCache; }, false);
  check([](Scene& s) { s.light_cache_samples = 128; }, true);
  check([](Scene& s) { s.max_bounces = 2; }, false);
  check([](Scene& s) { s.model = CloudModel::Physical; }, false);
  check([](Scene& s) { s.sigma_t = 3.0f; }, false);
  check([](Scene& s) { s.g = 0.5f; }, false);
  check([](Scene& s) { s.density = Density::Coverage; }, false);
  check([](Scene& s) { s.max_volume_bounces = 7; }, false);
  check([](Scene& s) { s.shadow_roulette = 2.0f; }, false);
  check([](Scene& s) { s.emission.y = 0.5f; }, false);
  EXPECT_EQ(changed, 26) << "one edit per field, each noticed by operator==";
  EXPECT_EQ(cache_changed, 10);
}

TEST(FileExtension, CaseInsensitiveSuffixes) {
  EXPECT_TRUE(has_extension("a/b.png", ".png"));
  EXPECT_TRUE(has_extension("X.PNG", ".png"));
  EXPECT_TRUE(has_extension("dragon.Ply.GZ", ".ply.gz"));
  EXPECT_FALSE(has_extension("dragon.ply.gz", ".ply"));
  EXPECT_FALSE(has_extension("png", ".png"));
  EXPECT_FALSE(has_extension("", ".obj"));
  EXPECT_FALSE(has_extension("x.objx", ".obj"));
}

}  // namespace
}  // namespace oc
