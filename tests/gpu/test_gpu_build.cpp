// GPU octree build (render/cuda/octree_build_cuda.h) against the CPU builder (octree/build.cpp):
// header, nodes, leaf codes, bricks and coverage identical byte for byte over the bundled models
// at several resolutions, both fills, with coverage, the full dragon, and the degenerate and
// sliver triangles (tests/common/octree_equality.h). Run on the GPU machine
// (scripts/device/gpu-check.sh).
#include <gtest/gtest.h>

#include <string>

#include "base/check.h"
#include "render/cuda/octree_build_cuda.h"
#include "tests/common/octree_equality.h"

namespace oc {
namespace {

#define REQUIRE_GPU_BUILD() \
  if (!cuda_build_available()) GTEST_SKIP() << "no usable CUDA device"

TEST(GpuBuild, IdenticalToTheCpuBuilderByteForByte) {
  REQUIRE_GPU_BUILD();
  const std::vector<test::BuildCase> cases = test::build_cases(true);
  CudaOctreeBuilder gpu;
  const Mesh* last = nullptr;
  size_t compared = 0;
  for (const test::BuildCase& c : cases) {
    if (c.mesh.get() != last) {
      gpu.set_mesh(*c.mesh);  // one upload a mesh, rebuilt at every case of it
      last = c.mesh.get();
    }
    const Octree ref = build_octree(*c.mesh, c.options);
    gpu.build(c.options);
    const Octree got = gpu.download();
    test::expect_identical(ref, got, c.name);
    const DeviceOctreeArrays& a = gpu.result();
    EXPECT_EQ(a.header.leaf_count, ref.header.leaf_count) << c.name;
    EXPECT_EQ(a.brick_count, ref.bricks.size()) << c.name;
    EXPECT_EQ(a.coverage != nullptr, !ref.coverage.empty()) << c.name;
    ++compared;
    std::printf("  %-40s leaves %9u nodes %9u  cpu %8.2f ms  gpu %8.3f ms\n", c.name.c_str(),
                ref.header.leaf_count, ref.header.node_count, ref.build_seconds * 1e3,
                gpu.last_build_seconds() * 1e3);
  }
  EXPECT_EQ(compared, cases.size());
}

// The same builder rebuilt many times (the viewer's slider) gives the same bytes each time.
TEST(GpuBuild, RebuildsAreRepeatable) {
  REQUIRE_GPU_BUILD();
  const Mesh bunny = load_mesh(test::equality_asset("bunny.obj"));
  CudaOctreeBuilder gpu;
  gpu.set_mesh(bunny);
  BuildOptions o;
  o.resolution = 0.005;
  o.fill = Fill::Solid;
  o.coverage = true;
  gpu.build(o);
  const Octree first = gpu.download();
  for (double r : {0.02, 0.003, 0.005}) {
    o.resolution = r;
    gpu.build(o);
  }
  test::expect_identical(first, gpu.download(), "rebuilt bunny r=0.005 solid coverage");
}

// Over the budget: the CPU builder's refusal before anything is allocated, and the device
// steps' own accounting (estimate skipped) refuses with a message naming --max-octree-mb.
TEST(GpuBuild, RefusesOverBudget) {
  REQUIRE_GPU_BUILD();
  const Mesh bunny = load_mesh(test::equality_asset("bunny.obj"));
  CudaOctreeBuilder gpu;
  gpu.set_mesh(bunny);
  BuildOptions o;
  o.resolution = 0.002;
  o.fill = Fill::Solid;
  o.max_octree_mb = 4;
  std::string ref_msg;
  try {
    build_octree(bunny, o);
  } catch (const Error& e) {
    ref_msg = e.what();
  }
  try {
    gpu.build(o);
    FAIL() << "not refused";
  } catch (const Error& e) {
    EXPECT_EQ(ref_msg, e.what());
  }
  try {
    gpu.build(o, false);
    FAIL() << "not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--max-octree-mb"), std::string::npos) << e.what();
  }
  // Still usable after a refusal.
  o.max_octree_mb = 4096;
  o.resolution = 0.01;
  gpu.build(o);
  test::expect_identical(build_octree(bunny, o), gpu.download(), "after refusal");
}

}  // namespace
}  // namespace oc
