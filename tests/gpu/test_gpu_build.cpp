// GPU octree build (octree/cuda/octree_build_cuda.h) against the CPU builder (octree/build.cpp):
// header, nodes, leaf codes, bricks and coverage identical byte for byte over the bundled models
// at several resolutions, both fills, with coverage, the full dragon, and the degenerate and
// sliver triangles (tests/common/octree_equality.h). Run on the GPU machine
// (scripts/device/gpu-check.sh).
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "app/backend_octree.h"
#include "app/render_job.h"
#include "base/check.h"
#include "octree/cuda/octree_build_cuda.h"
#include "render/cuda/cuda_renderer.h"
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

// The CUDA renderer drawing the GPU build's device arrays (copied within the device) renders the
// same image, to the bit, as drawing the CPU builder's octree uploaded from the host: the bunny
// scene, solid fill with coverage, the beauty and the leaf-count AOV.
TEST(GpuBuild, RendererOnTheDeviceOctreeEqualsTheUploadedOne) {
  REQUIRE_GPU_BUILD();
  RenderJob job;
  load_scene_file(test::equality_asset("scenes/bunny.json"), job);
  job.frame.width = 96;
  job.frame.height = 72;
  job.build.fill = Fill::Solid;
  job.build.coverage = true;
  const auto mesh = std::make_shared<const Mesh>(load_mesh(job.model));
  const Octree cpu = build_octree(*mesh, job.build);
  OctreeBuildSession session;
  std::string note;
  const Octree gpu = session.build(mesh, job.build, BuildPlace{true, true, false}, &note);
  ASSERT_EQ(note.rfind("built on the GPU", 0), 0u) << note;
  ASSERT_TRUE(gpu.device != nullptr);
  test::expect_identical(cpu, gpu, "session build");
  for (Aov aov : {Aov::Beauty, Aov::Count}) {
    job.frame.aov = aov;
    auto render = [&](const Octree& tree) {
      auto r = make_cuda_renderer();
      r->set_octree(tree);  // gpu: its device arrays, copied within the device
      r->set_frame(job.scene, job.camera, job.frame);
      r->render_pass(4);
      std::vector<float> rgb;
      r->film().read_mean(rgb);
      return rgb;
    };
    const std::vector<float> a = render(cpu), b = render(gpu);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float))) << "aov " << int(aov);
    double sum = 0;
    for (float v : a) sum += v;
    EXPECT_GT(sum, 0.0) << "an empty image proves nothing";
  }
}

}  // namespace
}  // namespace oc
