// GPU proof (run on the GPU machine by scripts/device/gpu-check.sh): the traversal suite on the
// device, bit-identical to the CPU reference and checked against the brute force; CPU and GPU
// renders of the same scene, seed and spp agree (AOV count identical, beauty relMSE far under the
// noise); no NaN or Inf anywhere in the accumulation.
#include <cuda_runtime.h>
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "../common/exact_oracle.h"
#include "../common/exact_rays.h"
#include "../common/traversal_oracle.h"
#include "app/image_io.h"
#include "app/render_job.h"
#include "base/check.h"
#include "octree/build_grid.h"
#include "render/cuda/cuda_renderer.h"
#include "render/cuda/trace_rays.h"
#include "render/renderer.h"
#include "tests/common/backend_image_tests.h"
#include "tests/gpu/sample_values.h"

namespace oc {
namespace {

using namespace oc::test;

bool have_gpu() {
  try {
    make_cuda_renderer();
    return true;
  } catch (const Error&) {
    return false;
  }
}

#define REQUIRE_GPU() \
  if (!have_gpu()) GTEST_SKIP() << "no usable CUDA device"

// per_family rays of each family: maker seed seed0 + step * family + 1000 * param.
template <class Maker, class R>
void make_family_rays(const Octree& tree, int families, int per_family, uint64_t seed0,
                      uint64_t step, int param, std::vector<R>& rays, std::vector<float>& tmin,
                      std::vector<float>& tmax, std::vector<int>& family) {
  for (int fam = 0; fam < families; ++fam) {
    Maker maker{{tree, std::mt19937_64(seed0 + step * uint64_t(fam) + 1000 * uint64_t(param))}};
    for (int i = 0; i < per_family; ++i) {
      float a, b;
      rays.push_back(maker.make(fam, a, b));
      tmin.push_back(a);
      tmax.push_back(b);
      family.push_back(fam);
    }
  }
}

class GpuTraversal : public ::testing::TestWithParam<int> {};

TEST_P(GpuTraversal, BitIdenticalToCpuAndMatchesBruteForce) {
  REQUIRE_GPU();
  const Case& c = cases()[size_t(GetParam())];
  const LeafBoxes boxes = boxes_of(c.tree);
  const int per_family = c.tree.header.leaf_count < 4000 ? 20000 : 3000;
  std::vector<Ray> rays;
  std::vector<float> tmin, tmax;
  std::vector<int> family;
  make_family_rays<RayMaker>(c.tree, kFamilyCount, per_family, 99, 13, GetParam(), rays, tmin, tmax,
                             family);
  const uint32_t max_hits = 4096;
  std::vector<TraceHit> hits;
  std::vector<uint32_t> counts, steps;
  cuda_trace_rays(c.tree, rays, tmin, tmax, max_hits, hits, counts, steps);
  int mismatches = 0, oracle_failures = 0;
  std::string first;
  for (size_t i = 0; i < rays.size(); ++i) {
    std::vector<Hit> cpu;
    CollectVisitor v{&cpu};
    const TraversalResult r = traverse(c.tree.view(), rays[i], tmin[i], tmax[i], v);
    ASSERT_LE(counts[i], max_hits);
    bool same = counts[i] == cpu.size() && steps[i] == r.steps;
    for (size_t k = 0; same && k < cpu.size(); ++k) {
      const TraceHit& g = hits[i * max_hits + k];
      same = g.leaf == cpu[k].leaf && std::memcmp(&g.t0, &cpu[k].t0, 4) == 0 &&
             std::memcmp(&g.t1, &cpu[k].t1, 4) == 0;
    }
    if (!same && mismatches++ == 0)
      first = std::string(family_name(family[i])) + ": GPU and CPU differ";
    std::vector<Hit> gpu;
    for (uint32_t k = 0; k < counts[i]; ++k)
      gpu.push_back(
          {hits[i * max_hits + k].leaf, hits[i * max_hits + k].t0, hits[i * max_hits + k].t1});
    const std::string err = check_hits(c.tree, boxes, rays[i], tmin[i], tmax[i], gpu, true);
    if (!err.empty() && oracle_failures++ == 0 && first.empty())
      first = std::string(family_name(family[i])) + ": " + err;
  }
  EXPECT_EQ(mismatches, 0) << c.name << ": " << first;
  EXPECT_EQ(oracle_failures, 0) << c.name << ": " << first;
  RecordProperty("rays", int(rays.size()));
}

INSTANTIATE_TEST_SUITE_P(Models, GpuTraversal, ::testing::Range(0, 7));

// The backend image suite (tests/common/backend_image_tests.cpp) on the GPU.
INSTANTIATE_TEST_SUITE_P(Cuda, BackendImage, ::testing::Values("cuda"));

// The double-precision rays of the exact suite on the device: bit-identical to the CPU, and the
// exact leaves in order outside the near-tie bound (tests/common/exact_oracle.h).
class GpuTraversalExact : public ::testing::TestWithParam<int> {};

TEST_P(GpuTraversalExact, ExactLeavesOutsideTheNearTieBound) {
  REQUIRE_GPU();
  const Case& c = cases()[size_t(GetParam())];
  const ExactOracle oracle(c.tree);
  const int per_family = 12000;
  std::vector<RayD> rays;
  std::vector<float> tmin, tmax;
  std::vector<int> family;
  make_family_rays<RayMakerD>(c.tree, kdFamilyCount, per_family, 4242, 31, GetParam(), rays, tmin,
                              tmax, family);
  const uint32_t max_hits = 4096;
  std::vector<TraceHit> hits;
  std::vector<uint32_t> counts, steps;
  cuda_trace_rays(c.tree, rays, tmin, tmax, max_hits, hits, counts, steps);
  std::atomic<long> differ_cpu{0}, failures{0}, near{0}, in_bound{0};
  std::vector<std::string> first(rays.size() > 0 ? 1 : 0);
  tbb::parallel_for(size_t(0), rays.size(), [&](size_t i) {
    std::vector<Hit> cpu;
    CollectVisitor v{&cpu};
    const TraversalResult r = traverse(c.tree.view(), rays[i], tmin[i], tmax[i], v);
    bool same = counts[i] == cpu.size() && steps[i] == r.steps;
    for (size_t k = 0; same && k < cpu.size(); ++k) {
      const TraceHit& g = hits[i * max_hits + k];
      same = g.leaf == cpu[k].leaf && std::memcmp(&g.t0, &cpu[k].t0, 4) == 0 &&
             std::memcmp(&g.t1, &cpu[k].t1, 4) == 0;
    }
    if (!same) ++differ_cpu;
    const ExactResult ex = oracle.run(rays[i], double(tmin[i]), double(tmax[i]));
    if (ex.near_tie) ++near;
    bool exact = counts[i] == ex.leaves.size();
    for (size_t k = 0; exact && k < ex.leaves.size(); ++k)
      exact = hits[i * max_hits + k].leaf == ex.leaves[k];
    if (!exact) {
      if (ex.near_tie)
        ++in_bound;
      else
        ++failures;
    }
  });
  std::printf(
      "[exact gpu] %s: %zu rays, %ld near-ties, %ld of them differ from exact, %ld failures, %ld "
      "differ from the CPU\n",
      c.name.c_str(), rays.size(), near.load(), in_bound.load(), failures.load(),
      differ_cpu.load());
  EXPECT_EQ(differ_cpu.load(), 0) << c.name;
  EXPECT_EQ(failures.load(), 0) << c.name;
  RecordProperty("rays", int(rays.size()));
}

INSTANTIATE_TEST_SUITE_P(Models, GpuTraversalExact, ::testing::Range(0, 7));

RenderJob small_job(Aov aov, LightEstimator est, bool jitter) {
  RenderJob job;
  load_scene_file(test::asset("scenes/bunny-glass.json"), job);
  job.frame.width = 96;
  job.frame.height = 72;
  job.frame.aov = aov;
  job.frame.jitter = jitter;
  job.scene.estimator = est;
  return job;
}

// The same octree and frame on the CPU and the GPU, spp samples in passes of 4: both means.
// Returns the samples both films dropped.
double render_tree_both(const Octree& tree, const RenderJob& job, uint32_t spp,
                        std::vector<float>& cpu, std::vector<float>& gpu) {
  auto c = make_cpu_renderer();
  auto g = make_cuda_renderer();
  for (Renderer* r : {c.get(), g.get()}) {
    r->set_octree(tree);
    r->set_frame(job.scene, job.camera, job.frame);
    for (uint32_t done = 0; done < spp; done += 4) r->render_pass(4);
  }
  c->film().read_mean(cpu);
  g->film().read_mean(gpu);
  return g->film().dropped_samples() + c->film().dropped_samples();
}

void render_both(const RenderJob& job, uint32_t spp, std::vector<float>& cpu,
                 std::vector<float>& gpu, double& dropped) {
  const Mesh mesh = load_mesh(job.model);
  dropped = render_tree_both(build_octree(mesh, job.build), job, spp, cpu, gpu);
}

TEST(GpuRender, CountAovIdenticalToCpu) {
  REQUIRE_GPU();
  for (bool jitter : {false, true}) {
    std::vector<float> cpu, gpu;
    double dropped;
    render_both(small_job(Aov::Count, LightEstimator::ShadowRays, jitter), 8, cpu, gpu, dropped);
    ASSERT_EQ(cpu.size(), gpu.size());
    size_t differ = 0;
    for (size_t i = 0; i < cpu.size(); ++i) differ += cpu[i] != gpu[i];
    EXPECT_EQ(differ, 0u) << "jitter " << jitter;
    EXPECT_GT(*std::max_element(cpu.begin(), cpu.end()), 1.0f);
  }
}

TEST(GpuRender, TransmittanceAovIdenticalToCpu) {
  REQUIRE_GPU();
  std::vector<float> cpu, gpu;
  double dropped;
  render_both(small_job(Aov::Transmittance, LightEstimator::ShadowRays, true), 8, cpu, gpu,
              dropped);
  size_t differ = 0;
  for (size_t i = 0; i < cpu.size(); ++i) differ += std::fabs(cpu[i] - gpu[i]) > 1e-6f;
  EXPECT_EQ(differ, 0u);
}

TEST(GpuRender, BeautyAgreesFarUnderTheNoise) {
  REQUIRE_GPU();
  for (LightEstimator est : {LightEstimator::ShadowRays, LightEstimator::LightCache}) {
    const uint32_t spp = 64;
    std::vector<float> cpu, gpu, cpu_other_seed, g2;
    double dropped;
    RenderJob job = small_job(Aov::Beauty, est, true);
    render_both(job, spp, cpu, gpu, dropped);
    EXPECT_EQ(dropped, 0.0);
    for (float v : gpu) ASSERT_TRUE(std::isfinite(v));
    // The noise at this spp: the same renderer with another seed.
    job.frame.seed = 777;
    render_both(job, spp, cpu_other_seed, g2, dropped);
    const double diff = relative_mse(gpu, cpu);
    const double noise = relative_mse(cpu_other_seed, cpu);
    EXPECT_GT(noise, 0.0);
    EXPECT_LT(diff, noise * 0.01) << "estimator " << int(est) << ": CPU-GPU relMSE " << diff
                                  << ", noise " << noise;
    std::printf("[ info     ] estimator %d: CPU-GPU relMSE %.3g, seed-to-seed noise relMSE %.3g\n",
                int(est), diff, noise);
  }
}

// The exact light cache on both backends, shell and solid (issue 11): the same bits per leaf
// (fixed summation order, no FMA), and the GPU's build time printed beside the CPU's.
TEST(GpuRender, LightCacheIdenticalToCpu) {
  REQUIRE_GPU();
  RenderJob job = small_job(Aov::Beauty, LightEstimator::LightCache, true);
  const Mesh mesh = load_mesh(job.model);
  for (Fill fill : {Fill::Shell, Fill::Solid}) {
    BuildOptions o = job.build;
    o.resolution = 0.01;
    o.fill = fill;
    const Octree tree = build_octree(mesh, o);
    auto c = make_cpu_renderer();
    auto g = make_cuda_renderer();
    std::vector<float> cc, gc;
    for (Renderer* r : {c.get(), g.get()}) {
      r->set_octree(tree);
      r->set_frame(job.scene, job.camera, job.frame);
      r->prepare_light_cache();
    }
    c->read_light_cache(cc);
    g->read_light_cache(gc);
    ASSERT_EQ(cc.size(), tree.header.leaf_count);
    ASSERT_EQ(gc.size(), cc.size());
    size_t differ = 0;
    for (size_t i = 0; i < cc.size(); ++i) differ += cc[i] != gc[i];
    EXPECT_EQ(differ, 0u) << fill_name(fill);
    EXPECT_EQ(g->stats().light_cache_builds, 1u);
    std::printf("[ info     ] light cache %s, %u leaves: CPU %.4f s, GPU %.4f s\n", fill_name(fill),
                tree.header.leaf_count, c->stats().light_cache_seconds,
                g->stats().light_cache_seconds);
  }
}

// The physical medium (render/medium.h) on both backends: the bundled cloud scene, small, with
// fewer bounces so the CPU side stays quick; optical depth and transmittance AOVs to rounding,
// beauty far under the noise (same seed), for uniform and coverage density.
RenderJob physical_job(Aov aov, Density density) {
  RenderJob job;
  load_scene_file(test::asset("scenes/bunny-cloud.json"), job);
  job.build.resolution = 0.02;
  job.scene.density = density;
  job.build.coverage = needs_coverage(job.scene);
  job.scene.max_volume_bounces = 64;
  job.frame.width = 80;
  job.frame.height = 60;
  job.frame.aov = aov;
  return job;
}

TEST(GpuRender, PhysicalAovsAgreeWithCpu) {
  REQUIRE_GPU();
  for (Density d : {Density::Uniform, Density::Coverage})
    for (Aov aov : {Aov::OpticalDepth, Aov::Transmittance}) {
      std::vector<float> cpu, gpu;
      double dropped;
      render_both(physical_job(aov, d), 4, cpu, gpu, dropped);
      ASSERT_EQ(cpu.size(), gpu.size());
      double worst = 0.0;
      for (size_t i = 0; i < cpu.size(); ++i)
        worst = std::max(
            worst, double(std::fabs(cpu[i] - gpu[i])) / std::max(1e-6, double(std::fabs(cpu[i]))));
      EXPECT_LT(worst, 1e-5) << "aov " << int(aov) << " density " << int(d);
      EXPECT_EQ(dropped, 0.0);
    }
}

TEST(GpuRender, PhysicalBeautyAgreesFarUnderTheNoise) {
  REQUIRE_GPU();
  // Uniform and coverage density, and a glowing medium (cloud.emission) with coverage.
  for (int variant = 0; variant < 3; ++variant) {
    const Density d = variant == 0 ? Density::Uniform : Density::Coverage;
    const uint32_t spp = 32;
    std::vector<float> cpu, gpu, cpu_other_seed, g2;
    double dropped;
    RenderJob job = physical_job(Aov::Beauty, d);
    if (variant == 2) job.scene.emission = Vec3(1.5f, 0.6f, 0.2f);
    render_both(job, spp, cpu, gpu, dropped);
    EXPECT_EQ(dropped, 0.0);
    job.frame.seed = 4242;
    render_both(job, spp, cpu_other_seed, g2, dropped);
    const double diff = relative_mse(gpu, cpu);
    const double noise = relative_mse(cpu_other_seed, cpu);
    EXPECT_GT(noise, 0.0);
    EXPECT_LT(diff, noise * 0.01) << "variant " << variant << ": CPU-GPU relMSE " << diff
                                  << ", noise " << noise;
    std::printf(
        "[ info     ] physical, variant %d (density %d%s): CPU-GPU relMSE %.3g, "
        "seed-to-seed %.3g\n",
        variant, int(d), variant == 2 ? ", emission" : "", diff, noise);
  }
}

// A volume model (octree/build_grid.h) on both backends: its per-leaf density uploaded with the
// octree and read by both models. The volume is a soft ball of voxels made here (density falling
// off towards its edge), or the baked smoke when assets/smoke-0012.vdb is there
// (scripts/make-smoke-vdb.sh), at its own voxel size and coarser (the box filter).
Mesh volume_ball() {
  auto g = std::make_shared<DensityGrid>();
  g->name = "density";
  g->voxel_size = 0.1;
  for (int x = -12; x <= 12; ++x)
    for (int y = -12; y <= 12; ++y)
      for (int z = -12; z <= 12; ++z) {
        const double r = std::sqrt(double(x * x + y * y + z * z)) / 12.0;
        if (r > 1.0) continue;
        g->voxels.push_back({x, y, z});
        g->values.push_back(float(2.0 * (1.0 - r * r) * (1.0 + 0.5 * std::sin(0.9 * x + 0.4 * y))));
      }
  Mesh m;
  m.source = "volume ball";
  m.grid = g;
  return m;
}

TEST(GpuRender, VolumeModelAgreesWithCpu) {
  REQUIRE_GPU();
  std::vector<std::pair<std::string, Mesh>> models;
  models.emplace_back("ball", volume_ball());
  const std::string smoke = test::asset("smoke-0012.vdb");
  if (std::filesystem::exists(smoke)) models.emplace_back("smoke", load_mesh(smoke));
  for (const auto& [name, mesh] : models)
    for (double coarser : {1.0, 2.5, -1.0, -2.5}) {  // negative: linear interpolation
      BuildOptions o;
      o.resolution_from_grid = std::fabs(coarser) == 1.0;
      o.resolution = grid_frame(mesh, 0.0, false).voxel_world * std::fabs(coarser);
      o.interpolation = coarser < 0.0 ? Interpolation::Linear : Interpolation::Box;
      const Octree tree = build_octree(mesh, o);
      ASSERT_FALSE(tree.density.empty());
      ASSERT_EQ(tree.density_corners.empty(), coarser > 0.0);
      for (CloudModel model : {CloudModel::Physical, CloudModel::OpacityPerLeaf}) {
        RenderJob job = model == CloudModel::Physical
                            ? physical_job(Aov::Beauty, Density::Uniform)
                            : small_job(Aov::Beauty, LightEstimator::ShadowRays, true);
        job.scene.sphere = false;
        job.scene.alpha = 0.3f;
        // Optical depth (physical) and transmittance (report model): to rounding.
        job.frame.aov = model == CloudModel::Physical ? Aov::OpticalDepth : Aov::Transmittance;
        std::vector<float> cpu, gpu, cpu2, gpu2;
        EXPECT_EQ(render_tree_both(tree, job, 4, cpu, gpu), 0.0);
        double worst = 0.0;
        for (size_t i = 0; i < cpu.size(); ++i)
          worst = std::max(worst, double(std::fabs(cpu[i] - gpu[i])) /
                                      std::max(1e-6, double(std::fabs(cpu[i]))));
        EXPECT_LT(worst, 1e-5) << name << " model " << int(model) << " x" << coarser;
        // Beauty: far under the noise.
        job.frame.aov = Aov::Beauty;
        EXPECT_EQ(render_tree_both(tree, job, 32, cpu, gpu), 0.0);
        job.frame.seed = 991;
        EXPECT_EQ(render_tree_both(tree, job, 32, cpu2, gpu2), 0.0);
        const double diff = relative_mse(gpu, cpu), noise = relative_mse(cpu2, cpu);
        EXPECT_GT(noise, 0.0);
        EXPECT_LT(diff, noise * 0.01) << name << " model " << int(model) << " x" << coarser;
        std::printf(
            "[ info     ] volume %s x%.1f %s, %s: %u leaves, CPU-GPU relMSE %.3g, noise %.3g\n",
            name.c_str(), std::fabs(coarser), coarser < 0.0 ? "linear" : "box",
            model == CloudModel::Physical ? "physical" : "report", tree.header.leaf_count, diff,
            noise);
      }
    }
}

// The defect once seen in the CUDA backend: with several samples looped inside one thread, about
// 1 pixel in 200 of the shadow-ray image differed from the CPU (BENCHMARKS.md, "Consistency").
// Every sample's value is compared here, bit for bit: looped against one sample a thread, each
// against the CPU, with FMA contraction off (the project's setting) and on (nvcc's default).
TEST(GpuRender, LoopedSamplesEqualFreshThreads) {
  REQUIRE_GPU();
  RenderJob job = small_job(Aov::Beauty, LightEstimator::ShadowRays, true);
  const Octree tree = build_octree(load_mesh(job.model), job.build);
  const RenderParams params =
      make_render_params(tree.view(), nullptr, nullptr, nullptr, job.scene, job.camera, job.frame);
  const uint32_t first = 3, samples = 16;
  const uint32_t pixels = uint32_t(job.frame.width * job.frame.height);
  std::vector<float> cpu(size_t(pixels) * samples * 3);
  for (uint32_t px = 0; px < pixels; ++px)
    for (uint32_t s = 0; s < samples; ++s) {
      const Vec3 v = render_sample(params, int(px % uint32_t(job.frame.width)),
                                   int(px / uint32_t(job.frame.width)), first + s);
      float* o = &cpu[(size_t(px) * samples + s) * 3];
      o[0] = v.x;
      o[1] = v.y;
      o[2] = v.z;
    }
  // Samples (not channels) whose value differs in any bit, and the largest relative difference.
  auto differ = [&](const std::vector<float>& a, const std::vector<float>& b, double& worst) {
    size_t n = 0;
    worst = 0;
    for (size_t k = 0; k < a.size(); k += 3) {
      bool d = false;
      for (int c = 0; c < 3; ++c) {
        d |= std::memcmp(&a[k + c], &b[k + c], 4) != 0;
        worst = std::max(
            worst, std::fabs(double(a[k + c]) - b[k + c]) / (std::fabs(double(b[k + c])) + 1e-3));
      }
      n += d;
    }
    return n;
  };
  for (const SampleValuesVariant& v : kSampleValuesVariants) {
    std::vector<float> looped, single;
    v.fn(tree, params, first, samples, true, looped);
    v.fn(tree, params, first, samples, false, single);
    double w_ls, w_lc, w_sc;
    const size_t ls = differ(looped, single, w_ls), lc = differ(looped, cpu, w_lc),
                 sc = differ(single, cpu, w_sc);
    std::printf(
        "[ info     ] %-40s %u pixels x %u samples: looped vs one-a-thread %zu differ (max rel "
        "%.3g); "
        "looped vs CPU %zu (%.3g); one-a-thread vs CPU %zu (%.3g)\n",
        v.name, pixels, samples, ls, w_ls, lc, w_lc, sc, w_sc);
    if (v.production)
      EXPECT_EQ(ls, 0u) << "looped samples differ from fresh threads with the renderer's settings";
  }
}

// The viewer's interop path: the CUDA film tone-maps into device memory (DevicePixels) the same
// bytes it writes into host memory (HostPixels); the CPU backend has no device film at all.
TEST(GpuRender, DeviceFilmTonemapsIntoDeviceMemory) {
  REQUIRE_GPU();
  RenderJob job = small_job(Aov::Beauty, LightEstimator::LightCache, true);
  const Octree tree = build_octree(load_mesh(job.model), job.build);
  auto g = make_cuda_renderer();
  g->set_octree(tree);
  g->set_frame(job.scene, job.camera, job.frame);
  g->render_pass(4);
  ASSERT_NE(g->device_film(), nullptr);
  EXPECT_EQ(make_cpu_renderer()->device_film(), nullptr);
  const size_t bytes = size_t(job.frame.width) * job.frame.height * 4;
  std::vector<uint8_t> host(bytes), from_device(bytes);
  const ToneMap tone{1.5f, /*flip_y=*/true};
  g->film().tonemap(HostPixels{host.data()}, tone);
  uint8_t* d = nullptr;
  ASSERT_EQ(cudaMalloc(&d, bytes), cudaSuccess);
  g->device_film()->tonemap(DevicePixels{d}, tone);
  ASSERT_EQ(cudaMemcpy(from_device.data(), d, bytes, cudaMemcpyDeviceToHost), cudaSuccess);
  cudaFree(d);
  EXPECT_EQ(host, from_device);
  EXPECT_GT(*std::max_element(host.begin(), host.end()), 100);
}

// Issue 10: an octree that does not fit on the card (here: the card filled by this test first)
// is refused with a clear error, and the octree before it keeps rendering the same image.
TEST(GpuRender, OctreeThatDoesNotFitKeepsTheOldOne) {
  REQUIRE_GPU();
  RenderJob job = small_job(Aov::Beauty, LightEstimator::LightCache, true);
  const Mesh mesh = load_mesh(job.model);
  const Octree small = build_octree(mesh, job.build);
  BuildOptions fine = job.build;
  fine.resolution = 0.004;
  const Octree big = build_octree(mesh, fine);
  auto g = make_cuda_renderer();
  g->set_octree(small);
  g->set_frame(job.scene, job.camera, job.frame);
  g->render_pass(2);
  std::vector<float> before, after;
  g->film().read_mean(before);
  // Fill the card: 256 MiB blocks, then 1 MiB blocks, until nothing more fits.
  std::vector<void*> hog;
  for (size_t block : {size_t(256) << 20, size_t(1) << 20}) {
    void* p = nullptr;
    while (cudaMalloc(&p, block) == cudaSuccess) hog.push_back(p);
    (void)cudaGetLastError();
  }
  std::string message;
  try {
    g->set_octree(big);
  } catch (const Error& e) {
    message = e.what();
  }
  for (void* p : hog) cudaFree(p);
  EXPECT_NE(message.find("out of GPU memory"), std::string::npos) << "message: " << message;
  g->reset();
  g->render_pass(2);
  g->film().read_mean(after);
  EXPECT_EQ(after, before) << "the old octree must render the same image after the refusal";
}

TEST(GpuRender, WavefrontDesignComputesTheSameImage) {
  REQUIRE_GPU();
  RenderJob job = small_job(Aov::Beauty, LightEstimator::ShadowRays, true);
  const Octree tree = build_octree(load_mesh(job.model), job.build);
  std::vector<float> mega, wave;
  for (const char* design : {"megakernel", "wavefront"}) {
    setenv("OC_CUDA_DESIGN", design, 1);
    auto g = make_cuda_renderer();
    g->set_octree(tree);
    g->set_frame(job.scene, job.camera, job.frame);
    g->render_pass(8);
    g->film().read_mean(std::string(design) == "wavefront" ? wave : mega);
  }
  unsetenv("OC_CUDA_DESIGN");
  // The same paths with the same random numbers; only the order of the float sums differs.
  const double e = relative_mse(wave, mega);
  EXPECT_LT(e, 1e-8) << "wavefront vs megakernel relMSE " << e;
}

// Issue 20: persistent threads that regenerate finished paths (render/cuda/regenerate.cuh) give
// the megakernel's film to the bit: the physical medium (uniform, coverage, a volume model's
// densities), the opacity model, passes of several samples after earlier ones (the sample index
// carried on), a band of rows (the film's pixel offset), and every register cap the build has.
TEST(GpuRender, RegeneratingPathsEqualTheMegakernel) {
  REQUIRE_GPU();
  struct Case {
    std::string name;
    RenderJob job;
    Octree tree;
  };
  std::vector<Case> cases;
  for (Density d : {Density::Uniform, Density::Coverage}) {
    RenderJob job = physical_job(Aov::Beauty, d);
    cases.push_back({"physical density " + std::to_string(int(d)), job,
                     build_octree(load_mesh(job.model), job.build)});
  }
  {
    RenderJob job = physical_job(Aov::Beauty, Density::Uniform);
    job.scene.sphere = false;
    job.frame.row_begin = 17;  // a band of rows: film pixel p is image pixel p + 17 w
    job.frame.rows = 30;
    BuildOptions o;
    const Mesh ball = volume_ball();
    o.resolution_from_grid = true;
    o.resolution = grid_frame(ball, 0.0, false).voxel_world;
    cases.push_back({"physical volume, band", job, build_octree(ball, o)});
  }
  {
    RenderJob job = small_job(Aov::Beauty, LightEstimator::ShadowRays, true);
    cases.push_back({"opacity model", job, build_octree(load_mesh(job.model), job.build)});
  }
  // A pass of 1 sample, then one of 3, by a renderer made under the environment set now.
  auto render = [](const Case& c, std::vector<float>& mean) {
    auto g = make_cuda_renderer();
    g->set_octree(c.tree);
    g->set_frame(c.job.scene, c.job.camera, c.job.frame);
    g->render_pass(1);
    g->render_pass(3);
    g->film().read_mean(mean);
  };
  for (const Case& c : cases) {
    std::vector<float> mega, regen;
    setenv("OC_CUDA_DESIGN", "megakernel", 1);
    render(c, mega);
    setenv("OC_CUDA_DESIGN", "regenerate", 1);
    for (const char* regs : {"64", "80", "96", "128"}) {
      setenv("OC_CUDA_REGEN_REGS", regs, 1);
      render(c, regen);
      ASSERT_EQ(regen.size(), mega.size()) << c.name;
      size_t differ = 0;
      for (size_t i = 0; i < mega.size(); ++i) differ += regen[i] != mega[i];
      EXPECT_EQ(differ, 0u) << c.name << ", " << regs << " registers: " << differ << " of "
                            << mega.size() << " values differ";
      EXPECT_GT(*std::max_element(regen.begin(), regen.end()), 0.0f) << c.name;
    }
    unsetenv("OC_CUDA_REGEN_REGS");
  }
  unsetenv("OC_CUDA_DESIGN");
}

// Issue 19: the opacity model's megakernel at every register cap the build carries for it
// (OC_CUDA_PASS_REGS; "64" is the build's -maxrregcount), in both of its leaf-light kernels (the
// light cache's and the shadow rays', render/kernels.h), for a mesh and a volume model's
// densities; the ground's shadow ray is deferred to the next step on the GPU and traced at once
// on the CPU. Every cap gives the same film to the bit; a mesh's is the CPU's to the bit, a
// volume's within rounding (its (1 - alpha)^density is exp2f and log2f, which CUDA and the host
// library round differently: BackendImage.VolumeModelAgreesWithCpu).
TEST(GpuRender, OpacityKernelsEqualTheCpuAtEveryRegisterCap) {
  REQUIRE_GPU();
  BuildOptions grid;
  const Mesh ball = volume_ball();
  grid.resolution_from_grid = true;
  grid.resolution = grid_frame(ball, 0.0, false).voxel_world;
  const Octree volume = build_octree(ball, grid);
  setenv("OC_CUDA_DESIGN", "megakernel", 1);
  for (LightEstimator est : {LightEstimator::LightCache, LightEstimator::ShadowRays}) {
    const RenderJob job = small_job(Aov::Beauty, est, true);
    const Octree mesh = build_octree(load_mesh(job.model), job.build);
    for (const Octree* tree : {&mesh, &volume}) {
      std::vector<float> first;  // the GPU's film at the first cap
      for (const char* regs : {"64", "96", "128"}) {
        setenv("OC_CUDA_PASS_REGS", regs, 1);
        std::vector<float> cpu, gpu;
        EXPECT_EQ(render_tree_both(*tree, job, 8, cpu, gpu), 0.0);
        const std::string what =
            std::string(est == LightEstimator::LightCache ? "cache" : "shadow") +
            (tree == &mesh ? ", mesh, " : ", volume, ") + regs + " registers";
        EXPECT_EQ(gpu.size(), cpu.size()) << what;
        if (gpu.size() != cpu.size()) continue;
        EXPECT_GT(*std::max_element(gpu.begin(), gpu.end()), 0.0f) << what;
        if (first.empty()) first = gpu;
        size_t differ = 0, differ_cap = 0;
        for (size_t i = 0; i < cpu.size(); ++i) {
          differ += gpu[i] != cpu[i];
          differ_cap += gpu[i] != first[i];
        }
        EXPECT_EQ(differ_cap, 0u) << what << ": " << differ_cap << " of " << cpu.size()
                                  << " values differ from the first cap's";
        if (tree == &mesh)
          EXPECT_EQ(differ, 0u) << what << ": " << differ << " of " << cpu.size()
                                << " values differ from the CPU's";
        else
          EXPECT_LT(relative_mse(gpu, cpu), 1e-10) << what;
      }
    }
  }
  unsetenv("OC_CUDA_PASS_REGS");
  unsetenv("OC_CUDA_DESIGN");
}

}  // namespace
}  // namespace oc
