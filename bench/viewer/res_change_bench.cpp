// The viewer's resolution-change latency without a window: the time from a new resolution to the
// first image of the new octree, through the viewer's own parts (app/viewer_core: the builder
// thread, which builds on the GPU for the CUDA renderer unless --cpu-build, the wireframe boxes
// and the host copy included) and the renderer (the octree installed, one pass of one sample at
// the frame size, the light cache deferred as in the viewer, so the first image is drawn with
// shadow rays). What it leaves out: the frame loop's polling (one frame, about 16 ms at 60 Hz)
// and the display's copy. Each step's time is printed; medians of --repeats changes.
//   oc_res_change_bench [--backend cuda|cpu] [--model PATH] [--scene FILE]
//                       [--res 0.005,0.004,0.0035] [--fill shell|solid] [--size 1920x1080]
//                       [--repeats 3] [--cpu-build]
// Each change goes from the previous resolution of the list to the next (the first one is built
// once before the timing starts), cycling through the list --repeats times.
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/render_job.h"
#include "app/renderer_factory.h"
#include "app/viewer_core/octree_builder_thread.h"
#include "base/check.h"
#include "bench/bench_stats.h"
#include "mesh/mesh.h"
#include "render/renderer.h"

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

using oc::bench::median;

// Waits for the builder's latest result (polled every 0.5 ms, as fast as a frame loop could).
oc::BuildResult wait_result(oc::OctreeBuilderThread& builder) {
  for (;;) {
    if (auto r = builder.poll()) return std::move(*r);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

int run(int argc, char** argv) {
  std::string backend = "cuda", model = std::string(OC_ASSET_DIR) + "/dragon_vrip.ply.gz";
  std::string scene_path = std::string(OC_ASSET_DIR) + "/scenes/dragon.json", fill = "shell";
  std::vector<double> res = {0.005, 0.004, 0.0035};
  int width = 1920, height = 1080, repeats = 3;
  bool cpu_build = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw oc::Error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--backend") {
      backend = value();
    } else if (a == "--model") {
      model = value();
    } else if (a == "--scene") {
      scene_path = value();
    } else if (a == "--fill") {
      fill = value();
    } else if (a == "--res") {
      res.clear();
      std::stringstream s(value());
      for (std::string t; std::getline(s, t, ',');) res.push_back(std::stod(t));
    } else if (a == "--size") {
      if (std::sscanf(value().c_str(), "%dx%d", &width, &height) != 2)
        throw oc::Error("--size expects WxH");
    } else if (a == "--repeats") {
      repeats = std::max(1, std::stoi(value()));
    } else if (a == "--cpu-build") {
      cpu_build = true;
    } else {
      throw oc::Error("unknown argument " + a);
    }
  }
  if (res.size() < 2) throw oc::Error("--res needs at least two resolutions to change between");
  oc::RenderJob job;
  if (!scene_path.empty()) oc::load_scene_file(scene_path, job);
  job.frame.width = width;
  job.frame.height = height;
  std::string note;
  std::unique_ptr<oc::Renderer> renderer = oc::make_renderer(oc::parse_backend(backend), &note);
  renderer->set_light_cache_deferred(true);  // as the viewer: shadow rays until the cache lands
  const bool gpu = renderer->backend() == oc::Backend::Cuda && !cpu_build;
  // The build this bench compares, whatever the product's default (app/backend_octree.cpp).
  ::setenv("OC_OCTREE_BUILD", gpu ? "gpu" : "cpu", 1);
  const auto t_load = Clock::now();
  auto mesh = std::make_shared<const oc::Mesh>(oc::load_mesh(model));
  std::printf(
      "model %s: %zu triangles, loaded in %.2f s; renderer %s; %dx%d; %s fill; build on %s\n",
      model.c_str(), mesh->triangles.size(), since(t_load), renderer->device_name().c_str(), width,
      height, fill.c_str(), gpu ? "the GPU" : "the CPU");

  oc::OctreeBuilderThread builder;
  auto request = [&](double r) {
    oc::BuildRequest q;
    q.mesh = mesh;
    q.resolution = r;
    q.fill = oc::parse_fill(fill);
    q.coverage = job.build.coverage;
    q.max_octree_mb = 16384;
    q.gpu_build = gpu;
    return q;
  };
  // The first octree and image, untimed (module load, the first allocations).
  builder.start(request(res[0]));
  oc::BuildResult first = wait_result(builder);
  if (!first.error.empty()) throw oc::Error(first.error);
  renderer->set_octree(*first.tree);
  renderer->set_frame(job.scene, job.camera, job.frame);
  renderer->render_pass(1);

  std::printf("%-9s %-9s %9s %9s %9s %9s %10s\n", "from", "to", "leaves", "build s", "install s",
              "pass s", "total s");
  std::vector<double> totals;
  for (int rep = 0; rep < repeats; ++rep) {
    for (size_t k = 1; k <= res.size(); ++k) {
      const double from = res[k - 1], to = res[k % res.size()];
      const auto t0 = Clock::now();
      builder.start(request(to));
      oc::BuildResult r = wait_result(builder);
      if (!r.error.empty()) throw oc::Error(r.error);
      const double t_build = since(t0);
      const auto t1 = Clock::now();
      renderer->set_octree(*r.tree);
      renderer->set_frame(job.scene, job.camera, job.frame);
      const double t_install = since(t1);
      const auto t2 = Clock::now();
      renderer->render_pass(1);  // blocks until the pass is done (and the device synchronised)
      const double t_pass = since(t2), total = since(t0);
      totals.push_back(total);
      std::printf("%-9g %-9g %9u %9.3f %9.3f %9.3f %10.3f\n", from, to, r.tree->header.leaf_count,
                  t_build, t_install, t_pass, total);
    }
  }
  std::printf("median new value -> first new image: %.3f s over %zu changes (min %.3f, max %.3f)\n",
              median(totals), totals.size(), *std::min_element(totals.begin(), totals.end()),
              *std::max_element(totals.begin(), totals.end()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oc_res_change_bench: %s\n", e.what());
    return 1;
  }
}
