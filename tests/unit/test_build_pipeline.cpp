// The data-parallel octree pipeline (octree/build_pipeline.h) run by its CPU executor equals the
// CPU builder (octree/build.cpp) byte for byte on every case of tests/common/octree_equality.h:
// the same pipeline the CUDA executor runs on the GPU (tests/gpu/test_gpu_build.cpp).
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "base/check.h"
#include "octree/build_pipeline_cpu.h"
#include "tests/common/octree_equality.h"

namespace oc {
namespace {

TEST(BuildPipeline, CpuExecutorEqualsTheBuilderByteForByte) {
  const std::vector<test::BuildCase> cases = test::build_cases(false);
  ASSERT_GT(cases.size(), 60u);
  size_t with_coverage = 0, solid = 0;
  for (const test::BuildCase& c : cases) {
    const Octree ref = build_octree(*c.mesh, c.options);
    const Octree got = build_octree_pipeline_cpu(*c.mesh, c.options);
    test::expect_identical(ref, got, c.name);
    if (std::getenv("OC_PRINT_BUILD_TIMES"))
      std::printf("  %-42s leaves %8u  builder %8.1f ms  pipeline %8.1f ms\n", c.name.c_str(),
                  ref.header.leaf_count, ref.build_seconds * 1e3, got.build_seconds * 1e3);
    ASSERT_GT(ref.header.leaf_count, 0u) << c.name;
    with_coverage += !ref.coverage.empty();
    solid += c.options.fill == Fill::Solid;
  }
  EXPECT_GT(with_coverage, 10u);
  EXPECT_GT(solid, 20u);
}

// A pipeline that differs in one leaf is caught: the comparison itself can fail.
TEST(BuildPipeline, TheComparisonSeesOneChangedByte) {
  const Mesh bunny = load_mesh(test::equality_asset("bunny.obj"));
  BuildOptions o;
  o.resolution = 0.02;
  o.coverage = true;
  const Octree ref = build_octree(bunny, o);
  Octree got = build_octree_pipeline_cpu(bunny, o);
  got.coverage[got.coverage.size() / 2] ^= 1;
  ::testing::TestPartResultArray failures;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
    test::expect_identical(ref, got, "changed coverage");
  }
  EXPECT_EQ(failures.size(), 1);
  got = build_octree_pipeline_cpu(bunny, o);
  got.nodes[got.nodes.size() / 3].child_mask ^= 2;
  ::testing::TestPartResultArray node_failures;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &node_failures);
    test::expect_identical(ref, got, "changed node");
  }
  EXPECT_EQ(node_failures.size(), 1);
}

// Over the budget: the estimate's refusal (the CPU builder's message), and a step's own
// accounting refuses before it allocates.
TEST(BuildPipeline, RefusesOverBudgetWithTheBuildersMessage) {
  const Mesh bunny = load_mesh(test::equality_asset("bunny.obj"));
  BuildOptions o;
  o.resolution = 0.002;
  o.fill = Fill::Solid;
  o.max_octree_mb = 4;
  std::string ref_msg, got_msg;
  try {
    build_octree(bunny, o);
  } catch (const Error& e) {
    ref_msg = e.what();
  }
  try {
    build_octree_pipeline_cpu(bunny, o);
  } catch (const Error& e) {
    got_msg = e.what();
  }
  EXPECT_FALSE(ref_msg.empty());
  EXPECT_EQ(ref_msg, got_msg);
  // Skipping the estimate, the pipeline's own accounting refuses a step.
  HostExec ex;
  PipelineMesh<HostExec> pm;
  pm.upload(ex, bunny);
  try {
    build_octree_pipeline(ex, pm, bunny, o, false);
    FAIL() << "not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--max-octree-mb"), std::string::npos) << e.what();
  }
}

TEST(BuildPipeline, CanBeCancelledAndRefusesBadResolutions) {
  const Mesh bunny = load_mesh(test::equality_asset("bunny.obj"));
  BuildOptions o;
  o.resolution = 0.01;
  std::atomic<bool> cancel{true};
  o.cancel = &cancel;
  EXPECT_THROW(build_octree_pipeline_cpu(bunny, o), Error);
  o.cancel = nullptr;
  o.resolution = -1;
  EXPECT_THROW(build_octree_pipeline_cpu(bunny, o), Error);
  o.resolution = 1e-9;
  EXPECT_THROW(build_octree_pipeline_cpu(bunny, o), Error);
}

}  // namespace
}  // namespace oc
