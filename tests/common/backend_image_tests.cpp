// One image suite for every backend (parametrised by its name): compiled into the CPU unit tests
// (instantiated for "cpu", tests/unit/test_backend_cpu.cpp) and into the GPU tests (for "cuda",
// tests/gpu/test_gpu.cpp), so both backends answer to the same assertions.
//
// The reference: a small render against a committed image (tests/data/bunny-ref-64x48-16spp.pfm,
// made by this renderer and checked by eye). The tolerance is relMSE 1e-4 (docs/method.md,
// section 6): bit-level changes (another libm) stay far under it; a real regression does not
// (a 6% change of alpha alone exceeds it fourfold). OC_UPDATE_REFERENCE=1 rewrites the
// reference after an intended change of the image (from the CPU suite).
#include "tests/common/backend_image_tests.h"

#include <cstdlib>
#include <cstring>

#include "app/image_io.h"
#include "app/render_job.h"
#include "app/renderer_factory.h"
#include "base/check.h"
#include "tests/unit/test_helpers.h"

namespace oc::test {

std::unique_ptr<Renderer> BackendImage::make() const {
  try {
    return make_renderer(parse_backend(GetParam()), nullptr);
  } catch (const Error&) {
    return nullptr;
  }
}

#define MAKE_RENDERER_OR_SKIP(r) \
  auto r = make();               \
  if (!r) GTEST_SKIP() << "backend " << GetParam() << " is not usable here"

namespace {

// The committed reference; OCTOCLOUD_TEST_DATA overrides the source-tree folder (binaries run
// on another machine).
const std::string kReference =
    std::string(std::getenv("OCTOCLOUD_TEST_DATA") ? std::getenv("OCTOCLOUD_TEST_DATA")
                                                   : OC_TEST_DATA_DIR) +
    "/bunny-ref-64x48-16spp.pfm";

struct Small {
  RenderJob job;
  Octree tree;
};

Small small_bunny(float alpha, LightEstimator est = LightEstimator::LightCache) {
  Small s;
  load_scene_file(asset("scenes/bunny.json"), s.job);
  s.job.frame.width = 64;
  s.job.frame.height = 48;
  s.job.scene.alpha = alpha;
  s.job.scene.estimator = est;
  s.tree = build_octree(load_mesh(s.job.model), s.job.build);
  return s;
}

std::vector<float> render(Renderer& r, const Small& s, uint32_t spp, uint32_t per_pass) {
  r.set_octree(s.tree);
  r.set_frame(s.job.scene, s.job.camera, s.job.frame);
  while (r.samples_done() < spp) r.render_pass(std::min(per_pass, spp - r.samples_done()));
  std::vector<float> rgb;
  r.film().read_mean(rgb);
  return rgb;
}

}  // namespace

TEST_P(BackendImage, SmallBunnyRenderMatchesTheReference) {
  MAKE_RENDERER_OR_SKIP(r);
  const std::vector<float> img = render(*r, small_bunny(0.35f), 16, 16);
  if (std::getenv("OC_UPDATE_REFERENCE") && r->backend() == Backend::Cpu)
    write_pfm(kReference, img, 64, 48);
  int w, h;
  const std::vector<float> ref = read_pfm(kReference, w, h);
  ASSERT_EQ(w, 64);
  ASSERT_EQ(h, 48);
  const double e = relative_mse(img, ref);
  EXPECT_LT(e, 1e-4) << "relMSE against the committed reference: " << e;
  // The reference is a real image: cloud, ground and sky, not a flat field.
  float lo = 1e30f, hi = -1e30f;
  for (float v : ref) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GT(hi - lo, 0.3f);
}

TEST_P(BackendImage, ToleranceCatchesARealRegression) {
  MAKE_RENDERER_OR_SKIP(r);
  int w, h;
  const std::vector<float> ref = read_pfm(kReference, w, h);
  const double e = relative_mse(render(*r, small_bunny(0.33f), 16, 16), ref);
  EXPECT_GT(e, 3e-4) << "a 6% change of alpha must fail the reference test";
}

// The image does not depend on how samples are split into passes: every value identical.
TEST_P(BackendImage, PassSizeDoesNotChangeTheImage) {
  MAKE_RENDERER_OR_SKIP(r);
  for (LightEstimator est : {LightEstimator::ShadowRays, LightEstimator::LightCache}) {
    const Small s = small_bunny(0.35f, est);
    const std::vector<float> one = render(*r, s, 16, 1);
    r->reset();
    const std::vector<float> sixteen = render(*r, s, 16, 16);
    size_t differ = 0;
    for (size_t i = 0; i < one.size(); ++i)
      differ += std::memcmp(&one[i], &sixteen[i], sizeof(float)) != 0;
    EXPECT_EQ(differ, 0u) << "estimator " << int(est)
                          << ": 16 passes of 1 spp against 1 pass of 16";
  }
}

// set_frame with the inputs it already has keeps the samples; reset() drops them; any real
// change resets.
TEST_P(BackendImage, EqualFrameKeepsSamplesResetDropsThem) {
  MAKE_RENDERER_OR_SKIP(r);
  Small s = small_bunny(0.35f);
  r->set_octree(s.tree);
  EXPECT_TRUE(r->set_frame(s.job.scene, s.job.camera, s.job.frame));
  r->render_pass(2);
  EXPECT_FALSE(r->set_frame(s.job.scene, s.job.camera, s.job.frame));
  EXPECT_EQ(r->samples_done(), 2u);
  r->reset();
  EXPECT_EQ(r->samples_done(), 0u);
  r->render_pass(1);
  s.job.camera.fov_y_deg += 1.0f;
  EXPECT_TRUE(r->set_frame(s.job.scene, s.job.camera, s.job.frame));
  EXPECT_EQ(r->samples_done(), 0u);
}

// The light cache is built once for a beauty render with the cache estimator, again only when
// a field it reads changes, and never for an AOV or for shadow rays.
TEST_P(BackendImage, LightCacheBuiltOnlyWhenNeeded) {
  MAKE_RENDERER_OR_SKIP(r);
  Small s = small_bunny(0.35f);
  r->set_octree(s.tree);
  for (Aov aov : {Aov::Count, Aov::Transmittance}) {
    s.job.frame.aov = aov;
    r->set_frame(s.job.scene, s.job.camera, s.job.frame);
    r->render_pass(2);
  }
  EXPECT_EQ(r->stats().light_cache_builds, 0u) << "an AOV render built the light cache";
  s.job.frame.aov = Aov::Beauty;
  s.job.scene.estimator = LightEstimator::ShadowRays;
  r->set_frame(s.job.scene, s.job.camera, s.job.frame);
  r->render_pass(1);
  EXPECT_EQ(r->stats().light_cache_builds, 0u) << "the shadow-ray estimator built the light cache";
  s.job.scene.estimator = LightEstimator::LightCache;
  r->set_frame(s.job.scene, s.job.camera, s.job.frame);
  r->render_pass(1);
  EXPECT_EQ(r->stats().light_cache_builds, 1u);
  s.job.scene.light_intensity = s.job.scene.light_intensity * 2.0f;  // not read by the cache
  s.job.camera.eye.x += 0.1f;
  r->set_frame(s.job.scene, s.job.camera, s.job.frame);
  r->render_pass(1);
  EXPECT_EQ(r->stats().light_cache_builds, 1u) << "intensity and camera do not change the cache";
  s.job.scene.light_position.y += 0.1f;
  r->set_frame(s.job.scene, s.job.camera, s.job.frame);
  r->render_pass(1);
  EXPECT_EQ(r->stats().light_cache_builds, 2u) << "a moved light must rebuild the cache";
  r->set_octree(s.tree);
  r->render_pass(1);
  EXPECT_EQ(r->stats().light_cache_builds, 3u) << "a new octree must rebuild the cache";
}

// Accumulation keeps its precision at millions of samples (a float sum would stop growing near
// 2^24 and drift by parts in 10^4 already at 10^6): one pixel of constant sky radiance.
TEST_P(BackendImage, MillionsOfSamplesStayExact) {
  MAKE_RENDERER_OR_SKIP(r);
  RenderJob job;
  load_scene_file(asset("scenes/bunny.json"), job);
  job.frame.width = 1;
  job.frame.height = 1;
  job.camera.eye = Vec3(0, 2, 0);     // above the octree's root
  job.camera.target = Vec3(0, 3, 0);  // straight up: the sky, constant radiance
  job.camera.up = Vec3(0, 0, 1);
  job.camera.fov_y_deg = 1.0f;
  const Octree tree = build_octree(load_mesh(job.model), job.build);
  r->set_octree(tree);
  r->set_frame(job.scene, job.camera, job.frame);
  while (r->samples_done() < (1u << 21)) r->render_pass(1u << 16);
  std::vector<float> rgb;
  r->film().read_mean(rgb);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(rgb[c], job.scene.sky[c], 1e-6 * job.scene.sky[c]) << "channel " << c;
  EXPECT_EQ(r->film().dropped_samples(), 0.0);
}

// Tone mapping into host memory: the bytes are the sRGB encoding of the means.
TEST_P(BackendImage, TonemapIntoHostMemoryEncodesTheMeans) {
  MAKE_RENDERER_OR_SKIP(r);
  const Small s = small_bunny(0.35f);
  const std::vector<float> mean = render(*r, s, 4, 4);
  std::vector<uint8_t> rgba(size_t(64) * 48 * 4);
  r->film().tonemap(HostPixels{rgba.data()}, ToneMap{1.0f, /*flip_y=*/true});
  int worst = 0;
  for (int j = 0; j < 48; ++j)
    for (int i = 0; i < 64; ++i)
      for (int c = 0; c < 3; ++c) {
        const float v = mean[(size_t(j) * 64 + i) * 3 + c];
        const int want = int(srgb_encode(v) * 255.0f + 0.5f);
        const int got = rgba[(size_t(47 - j) * 64 + i) * 4 + c];  // flipped rows
        worst = std::max(worst, std::abs(want - got));
      }
  EXPECT_LE(worst, 1) << "tone-mapped bytes against the encoded means";
  EXPECT_EQ(rgba[3], 255);
}

}  // namespace oc::test
