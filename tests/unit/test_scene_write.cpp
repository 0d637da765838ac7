// The scene file writer (app/scene_write.cpp): every field survives load(save(job)). A field
// added to Scene, Camera or FrameSettings unseen fails to compile there (field_count guards).
#include <gtest/gtest.h>

#include <cmath>

#include "app/render_job.h"
#include "base/check.h"

namespace oc {
namespace {

// Every field away from its default, with values that have no short decimal (1/3, 0.1f + ulp).
RenderJob odd_job() {
  RenderJob j;
  j.model = "/tmp/some dir/it's a model.obj";
  j.build.resolution = 1.0 / 30.0;
  j.build.fill = Fill::Solid;
  Scene& s = j.scene;
  s.sky = Vec3(1.0f / 3.0f, 0.25f, std::nextafter(0.1f, 1.0f));
  s.ground = false;
  s.ground_y = -0.123456789f;
  s.ground_albedo = Vec3(0.1f, 0.2f, 0.3f);
  s.light_position = Vec3(-1.5f, 3.25f, 1e-7f);
  s.light_intensity = Vec3(100.0f, 2.0f / 3.0f, 0.0f);
  s.light_radius = 0.0125f;
  s.sphere = true;
  s.sphere_center = Vec3(0.5f, -0.25f, 0.7f);
  s.sphere_radius = 0.2f;
  s.sphere_material = SphereMaterial::Mirror;
  s.sphere_ior = 1.333f;
  s.sphere_tint = Vec3(0.9f, 0.8f, 0.7f);
  s.alpha = 0.123f;
  s.cloud_albedo = Vec3(0.97f, 0.5f, 1.0f);
  s.threshold = 0.01f;
  s.estimator = LightEstimator::LightCache;
  s.light_cache_samples = 17;
  s.max_bounces = 9;
  s.model = CloudModel::Physical;
  s.sigma_t = 12.5f;
  s.g = -0.85f;
  s.density = Density::Coverage;
  s.max_volume_bounces = 33;
  j.camera.eye = Vec3(0.3f, 0.4f, 2.0f / 7.0f);
  j.camera.target = Vec3(0.01f, -0.02f, 0.03f);
  j.camera.up = Vec3(0.0f, 1.0f, 0.1f);
  j.camera.fov_y_deg = 33.3f;
  j.frame.width = 321;
  j.frame.height = 123;
  j.frame.seed = 4294967295u;
  j.frame.jitter = false;
  j.frame.aov = Aov::OpticalDepth;
  j.spp = 77;
  j.exposure = 1.7f;
  j.light_cache_forced = true;
  return j;
}

void expect_same(const RenderJob& a, const RenderJob& b) {
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.build.resolution, b.build.resolution);
  EXPECT_EQ(a.build.fill, b.build.fill);
  EXPECT_EQ(a.build.coverage, needs_coverage(a.scene));
  EXPECT_EQ(b.build.coverage, needs_coverage(a.scene));
  EXPECT_TRUE(a.scene == b.scene);
  EXPECT_TRUE(a.camera == b.camera);
  EXPECT_TRUE(a.frame == b.frame);
  EXPECT_EQ(a.spp, b.spp);
  EXPECT_EQ(a.exposure, b.exposure);
  EXPECT_EQ(a.light_cache_forced, b.light_cache_forced);
}

TEST(SceneWrite, EveryFieldSurvivesARoundTrip) {
  RenderJob a = odd_job();
  a.build.coverage = needs_coverage(a.scene);
  RenderJob b;  // defaults everywhere: every value must come from the file
  load_scene_text(scene_json(a), "/elsewhere/scene.json", b);
  expect_same(a, b);
  // The other way round for the booleans and enums: defaults survive too.
  RenderJob d;
  d.model = "/m.obj";
  RenderJob e = odd_job();
  load_scene_text(scene_json(d), "/elsewhere/scene.json", e);
  expect_same(d, e);
  // Writing what was read gives the same text (a fixed point).
  EXPECT_EQ(scene_json(b), scene_json(a));
}

TEST(SceneWrite, RelativeModelBecomesAbsolute) {
  RenderJob a;
  a.model = "assets/bunny.obj";
  RenderJob b;
  load_scene_text(scene_json(a), "/elsewhere/scene.json", b);
  EXPECT_TRUE(b.model.size() > 0 && b.model[0] == '/') << b.model;
  EXPECT_NE(b.model.find("assets/bunny.obj"), std::string::npos);
}

TEST(SceneWrite, ShortDecimals) {
  const std::string text = scene_json(RenderJob{});
  EXPECT_NE(text.find("\"resolution\": 0.02"), std::string::npos) << text;
  EXPECT_NE(text.find("\"alpha\": 0.35"), std::string::npos) << text;
}

TEST(SceneWrite, DecimalTextAndParse) {
  EXPECT_EQ(parse_decimal("--res", "0.02"), 0.02);
  EXPECT_EQ(parse_decimal("--res", "2e-2"), 0.02);
  EXPECT_TRUE(std::isnan(parse_decimal("--res", "nan")));
  EXPECT_THROW(parse_decimal("--res", "0.02x"), Error);
  EXPECT_THROW(parse_decimal("--res", ""), Error);
  EXPECT_EQ(decimal_text(0.02), "0.02");
  EXPECT_EQ(decimal_text(1.0), "1");
  for (double v : {1.0 / 3.0, 0.1 + 0.2, 5e-324, 0.0123456789012345678})
    EXPECT_EQ(parse_decimal("x", decimal_text(v)), v) << decimal_text(v);
}

TEST(SceneWrite, SliderValuesSnapToShortDecimals) {
  // The float slider's 0.02 is 0.0199999996 (8,047 bunny leaves, not --res 0.02's 8,046).
  EXPECT_NE(double(0.02f), 0.02);
  EXPECT_EQ(round_to_digits(double(0.02f), 3), 0.02);
  EXPECT_EQ(round_to_digits(double(0.0123456f), 3), 0.0123);
  EXPECT_EQ(decimal_text(round_to_digits(double(0.00731f), 3)), "0.00731");
  EXPECT_EQ(decimal_text(1e-5), "1e-05");  // not "0.0000"
}

TEST(SceneWrite, RenderCommandQuotes) {
  EXPECT_EQ(render_command("/bin/oc", "/a b/it's.json", 16, "x.png"),
            "'/bin/oc' render --scene '/a b/it'\\''s.json' --spp 16 --out 'x.png'");
}

}  // namespace
}  // namespace oc
