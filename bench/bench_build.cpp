// Octree build figures (google benchmark): time, nodes, leaves and bytes for the full dragon at
// r = 0.03, 0.015, 0.005 and the bunny at 0.02, shell and solid; the same with the per-leaf
// coverage (".../coverage") for the bunny at 0.02, 0.01, 0.005 and the dragon at 0.004, beside
// the plain builds; and CPU samples per second for the bunny scene. Run: build/bench/bench_build
// (needs scripts/fetch-assets.sh for the dragon).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "app/render_job.h"
#include "octree/build.h"
#include "render/renderer.h"

namespace {

std::string asset(const std::string& name) {
  const char* env = std::getenv("OCTOCLOUD_ASSETS");
  return std::string(env ? env : OC_ASSET_DIR) + "/" + name;
}

const oc::Mesh* mesh(const std::string& name) {
  static std::map<std::string, oc::Mesh> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return &it->second;
  if (!std::filesystem::exists(asset(name))) return nullptr;
  return &cache.emplace(name, oc::load_mesh(asset(name))).first->second;
}

void build(benchmark::State& state, const std::string& model, double r, oc::Fill fill,
           bool coverage) {
  const oc::Mesh* m = mesh(model);
  if (!m) {
    state.SkipWithError((model + " missing: run scripts/fetch-assets.sh").c_str());
    return;
  }
  oc::BuildOptions o;
  o.resolution = r;
  o.fill = fill;
  o.coverage = coverage;
  oc::Octree t;
  for (auto _ : state) {
    t = oc::build_octree(*m, o);
    benchmark::DoNotOptimize(t.nodes.data());
  }
  state.counters["depth"] = t.header.depth;
  state.counters["nodes"] = t.header.node_count;
  state.counters["leaves"] = t.header.leaf_count;
  state.counters["bytes"] = double(t.bytes());
  if (coverage) state.counters["coverage_bytes"] = double(t.coverage_bytes());
}

void cpu_render(benchmark::State& state, oc::LightEstimator est) {
  oc::RenderJob job;
  oc::load_scene_file(asset("scenes/bunny.json"), job);
  job.frame.width = 256;
  job.frame.height = 256;
  job.scene.estimator = est;
  const oc::Octree t = oc::build_octree(oc::load_mesh(job.model), job.build);
  auto r = oc::make_cpu_renderer();
  r->set_octree(t);
  r->set_frame(job.scene, job.camera, job.frame);
  r->render_pass(1);  // warm-up and light cache
  for (auto _ : state) r->render_pass(1);
  state.counters["samples_per_second"] = benchmark::Counter(
      double(state.iterations()) * job.frame.width * job.frame.height, benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  using oc::Fill;
  for (Fill f : {Fill::Shell, Fill::Solid}) {
    const std::string fn = oc::fill_name(f);
    benchmark::RegisterBenchmark(("build/bunny/0.02/" + fn).c_str(), build, "bunny.obj", 0.02, f,
                                 false)
        ->Unit(benchmark::kMillisecond);
    for (double r : {0.03, 0.015, 0.005})
      benchmark::RegisterBenchmark(
          ("build/dragon/" + std::to_string(r).substr(0, 5) + "/" + fn).c_str(), build,
          "dragon_vrip.ply.gz", r, f, false)
          ->Unit(benchmark::kMillisecond)
          ->MinTime(1.0);
  }
  // Coverage beside the plain build of the same tree; CPU time of the whole process (all threads).
  for (Fill f : {Fill::Shell, Fill::Solid})
    for (bool cov : {false, true}) {
      const std::string suffix =
          std::string("/") + oc::fill_name(f) + (cov ? "/coverage" : "/plain");
      for (double r : {0.02, 0.01, 0.005})
        benchmark::RegisterBenchmark(
            ("build/bunny/" + std::to_string(r).substr(0, 5) + suffix).c_str(), build, "bunny.obj",
            r, f, cov)
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime()
            ->UseRealTime();
      benchmark::RegisterBenchmark(("build/dragon/0.004" + suffix).c_str(), build,
                                   "dragon_vrip.ply.gz", 0.004, f, cov)
          ->Unit(benchmark::kMillisecond)
          ->MeasureProcessCPUTime()
          ->UseRealTime();
    }
  benchmark::RegisterBenchmark("cpu_render/bunny/256x256/shadow", cpu_render,
                               oc::LightEstimator::ShadowRays)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("cpu_render/bunny/256x256/cache", cpu_render,
                               oc::LightEstimator::LightCache)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
