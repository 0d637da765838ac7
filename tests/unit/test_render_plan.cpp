// The render's plan (app/render_plan.h) without the binary: the estimator's automatic choice and
// its reason, the refusals and the pass schedule.
#include <gtest/gtest.h>

#include "app/render_plan.h"

namespace oc {
namespace {

RenderJob cache_job() {
  RenderJob job;
  job.scene.model = CloudModel::OpacityPerLeaf;
  job.scene.estimator = LightEstimator::LightCache;
  job.scene.light_cache_samples = 64;
  job.frame.width = 100;
  job.frame.height = 100;
  job.spp = 16;  // 100 x 100 x 16 x 10 = 1.6e6 shadow traversals
  job.max_memory_mb = 1024;
  return job;
}

TEST(RenderPlan, ShadowRaysWhereTheCacheCostsMore) {
  RenderJob job = cache_job();
  // 25,000 leaves x 64 = 1.6e6: not more than the shadow rays, the cache stays.
  EXPECT_EQ(choose_light_estimator(job, 25000).estimator, LightEstimator::LightCache);
  EXPECT_EQ(choose_light_estimator(job, 25000).reason, "as asked");
  const EstimatorChoice c = choose_light_estimator(job, 25001);
  EXPECT_EQ(c.estimator, LightEstimator::ShadowRays);
  EXPECT_NE(c.reason.find("25001 leaves x 64 samples"), std::string::npos) << c.reason;
  EXPECT_NE(c.reason.find("--light-cache on"), std::string::npos);
  job.light_cache_forced = true;  // --light-cache on, or the viewer's hand-off
  EXPECT_EQ(choose_light_estimator(job, 1u << 30).estimator, LightEstimator::LightCache);
  job.light_cache_forced = false;
  job.scene.model = CloudModel::Physical;  // the physical medium never reads the cache
  EXPECT_EQ(choose_light_estimator(job, 1u << 30).reason, "as asked");
}

TEST(RenderPlan, RefusesCachesThatWouldTakeHoursOrDoNotFit) {
  RenderJob job = cache_job();
  PlanFacts f;
  f.backend = Backend::Cpu;
  f.leaves = 1u << 26;  // x 64 = 2^32: the limit itself passes
  EXPECT_NO_THROW(check_light_cache(job, f));
  f.leaves += 1;
  try {
    check_light_cache(job, f);
    FAIL() << "a CPU cache of over 2^32 traversals was not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("hours on the CPU"), std::string::npos);
  }
  f.backend = Backend::Cuda;  // the GPU makes it in seconds
  EXPECT_NO_THROW(check_light_cache(job, f));
  f.held_bytes = 1024.0 * 1048576.0 - 4.0 * double(f.leaves) + 1.0;  // one byte short
  EXPECT_THROW(check_light_cache(job, f), Error);
  f.held_bytes -= 1.0;
  EXPECT_NO_THROW(check_light_cache(job, f));
}

TEST(RenderPlan, GpuMemoryIsCheckedBeforeUpload) {
  RenderJob job = cache_job();
  job.build.max_octree_mb = 1;
  PlanFacts f;
  BackendMemory need;
  need.octree = 2u << 20;
  EXPECT_NO_THROW(check_backend_memory(need, job, f));  // host memory: the budget's matter
  f.device = true;
  f.device_free = 1u << 30;
  f.device_name = "a test GPU";
  EXPECT_THROW(check_backend_memory(need, job, f), Error);  // over --max-octree-mb
  job.build.max_octree_mb = 4;
  EXPECT_NO_THROW(check_backend_memory(need, job, f));
  need.film = 1u << 30;
  try {
    check_backend_memory(need, job, f);
    FAIL() << "a render over the free GPU memory was not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("free on a test GPU"), std::string::npos) << e.what();
  }
}

TEST(RenderPlan, PassesFollowTheWholeImageAndTheBudgetSplitIsShared) {
  EXPECT_EQ(samples_per_pass(Backend::Cpu, 100, 100), 16u);
  EXPECT_EQ(samples_per_pass(Backend::Cpu, 1000, 1000), 1u);
  EXPECT_EQ(samples_per_pass(Backend::Cuda, 1000, 1000), 40u);
  EXPECT_EQ(samples_per_pass(Backend::Cuda, 100, 100), 64u);
  FrameSettings band;
  band.width = 10;
  band.height = 100;
  band.row_begin = 90;
  EXPECT_EQ(frame_bytes(band), 10u * 10u * 64u);  // the band's rows only
  EXPECT_DOUBLE_EQ(octree_share_mb(4096, 100, 10u << 20, 5u << 20), 85.0);
  EXPECT_DOUBLE_EQ(octree_share_mb(50, 100, 10u << 20, 5u << 20), 50.0);
  EXPECT_LE(octree_share_mb(4096, 10, 10u << 20, 1), 0.0);
}

}  // namespace
}  // namespace oc
