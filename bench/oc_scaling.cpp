// One point of the cost-against-work figures (bench/scaling.py drives it): a mesh loaded, an
// octree built at one resolution and fill, the primary rays traversed, and one render timed with
// one light estimator. Prints one JSON object on stdout; never passes or fails on time.
//
//   oc_scaling --model FILE [--scene FILE] --res R --fill shell|solid [--size WxH] [--spp N]
//              [--estimator shadow|cache|none] [--backend cpu|cuda] [--build-repeats K]
//              [--max-octree-mb M] [--out IMAGE.pfm] [--seed S]
//
// Figures: load seconds and file bytes; leaves, nodes, bytes (node array), traversal bytes; build
// seconds (the fastest of K builds, real time, and the process CPU seconds of that build); loop
// steps per primary ray (pixel-centre rays through the whole octree) and primary rays a second;
// for the render (unless --estimator none): seconds for N spp after a warm-up pass (the backend's
// pass timer: CUDA events on the GPU), the light cache's build seconds (its own figure, not in
// the render seconds), samples a second.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/image_io.h"
#include "app/render_job.h"
#include "app/renderer_factory.h"
#include "base/check.h"
#include "octree/build.h"
#include "render/renderer.h"

using namespace oc;

namespace {

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(int argc, char** argv) {
  CLI::App app{"one point of the scaling figures (bench/scaling.py)"};
  std::string model, scene, fill = "shell", size = "480x270", estimator = "shadow", backend = "cpu",
                            out;
  double res = 0.01, max_octree_mb = 16384;
  long long spp = 16;
  int build_repeats = 1;
  long long seed = 1;
  app.add_option("--model", model)->required();
  app.add_option("--scene", scene, "scene file for camera, light and cloud (default: built-in)");
  app.add_option("--res", res);
  app.add_option("--fill", fill);
  app.add_option("--size", size);
  app.add_option("--spp", spp);
  app.add_option("--estimator", estimator, "shadow | cache | none (build and traversal only)");
  app.add_option("--backend", backend);
  app.add_option("--build-repeats", build_repeats);
  app.add_option("--max-octree-mb", max_octree_mb);
  app.add_option("--out", out, "write the render here (.pfm)");
  app.add_option("--seed", seed, "random seed");
  CLI11_PARSE(app, argc, argv);
  if (spp < 1 || spp > 1000000) throw Error("--spp must be between 1 and 1000000");
  if (build_repeats < 1) throw Error("--build-repeats must be >= 1");

  RenderJob job;
  if (!scene.empty()) load_scene_file(scene, job);
  job.model = model;
  job.build.resolution = res;
  job.build.fill = parse_fill(fill);
  job.build.max_octree_mb = max_octree_mb;
  parse_size(size, job.frame.width, job.frame.height);
  job.frame.seed = uint32_t(seed);
  const bool render = estimator != "none";
  if (render) job.scene.estimator = parse_enum(kEstimatorNames, estimator, "--estimator");

  nlohmann::json j;
  const auto t_load = std::chrono::steady_clock::now();
  const Mesh mesh = load_mesh(model);
  j["load_seconds"] = since(t_load);
  j["file_bytes"] = uint64_t(std::filesystem::file_size(model));
  j["vertices"] = mesh.positions.size();
  j["triangles"] = mesh.triangles.size();

  Octree tree;
  double best = 1e300, best_cpu = 0;
  for (int k = 0; k < build_repeats; ++k) {
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    tree = build_octree(mesh, job.build);
    const double s = since(t0), c = cpu_seconds() - c0;
    if (s < best) best = s, best_cpu = c;
  }
  j["res"] = res;
  j["fill"] = fill;
  j["depth"] = tree.header.depth;
  j["leaves"] = tree.header.leaf_count;
  j["nodes"] = tree.header.node_count;
  j["bytes"] = tree.bytes();
  j["traversal_bytes"] = tree.traversal_bytes();
  j["build_seconds"] = best;
  j["build_cpu_seconds"] = best_cpu;

  std::string note;
  auto r = make_renderer(parse_backend(backend), &note);
  j["backend"] = backend_name(r->backend());
  j["device"] = r->device_name();
  r->set_octree(tree);
  r->set_frame(job.scene, job.camera, job.frame);
  uint64_t steps = 0;
  const uint32_t repeats = r->backend() == Backend::Cuda ? 20 : 1;
  const double trav = r->time_primary_traversal(repeats, steps);
  const double rays = double(job.frame.width) * job.frame.height * repeats;
  j["width"] = job.frame.width;
  j["height"] = job.frame.height;
  j["primary_steps_per_ray"] = double(steps) / rays;
  j["primary_rays_per_second"] = trav > 0 ? rays / trav : 0.0;

  if (render) {
    j["estimator"] = estimator;
    j["spp"] = spp;
    const auto t0 = std::chrono::steady_clock::now();
    r->render_pass(1);  // warm-up, and the light cache when the estimator reads it
    j["light_cache_seconds"] = r->stats().light_cache_seconds;
    j["warmup_seconds"] = since(t0);
    r->reset();
    double secs = 0;
    const uint32_t per_pass = r->backend() == Backend::Cuda ? 16 : 1;
    while (r->samples_done() < uint32_t(spp)) {
      r->render_pass(std::min<uint32_t>(per_pass, uint32_t(spp) - r->samples_done()));
      secs += r->stats().last_pass_seconds;
    }
    j["render_seconds"] = secs;
    j["samples_per_second"] = double(job.frame.width) * job.frame.height * double(spp) / secs;
    if (!out.empty()) {
      std::vector<float> rgb;
      r->film().read_mean(rgb);
      write_image(out, rgb, job.frame.width, job.frame.height, 1.0f);
    }
  }
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const Error& e) {
    std::cerr << "oc_scaling: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "oc_scaling: " << e.what() << "\n";
    return 1;
  }
}
