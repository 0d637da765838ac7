// Figures for BENCHMARKS.md: speed beside error (docs/method.md, section 6). Prints a table and
// writes JSON; references and images go to --out-dir. Not a test: it never passes or fails on
// time. Runs on any backend (--backend), meant for the GPU machine.
//
//   oc_figures --figure8 [--ref-spp 65536] [--ref FILE.pfm]   bunny r=0.02, 1024^2, 10..5000 spp
//   oc_figures --figure7 [--dragon FILE]                        dragon at r = 1 .. 0.005
//   oc_figures --estimators [--ref FILE.pfm]                    time to relMSE 1e-3 / 1e-4
//   oc_figures --throughput                                     samples/s, steps/s, passes/s
//   oc_figures --blocks                                         OC_CUDA_BLOCK sweep
//   oc_figures --physical [--phys-ref-spp 16384] [--phys-size 1024]   the physical cloud: time to
//                                                  relMSE 1e-2 / 1e-3, samples/s, scattering
//                                                  events a path, 1920x1080 passes/s;
//     [--phys-ref-seed S] [--phys-ref-only] [--phys-ref-add FILE:SPP ...]: the reference in parts
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/image_io.h"
#include "app/render_job.h"
#include "app/renderer_factory.h"
#include "base/check.h"
#include "octree/build.h"
#include "render/integrator.h"  // the path tracer, run directly for the traversal figures
#include "render/renderer.h"

using namespace oc;
using nlohmann::json;

namespace {

struct Setup {
  RenderJob job;
  Octree tree;
};

Setup load_setup(const std::string& scene, double res, int w, int h, LightEstimator est) {
  Setup s;
  load_scene_file(scene, s.job);
  if (res > 0) s.job.build.resolution = res;
  s.job.frame.width = w;
  s.job.frame.height = h;
  s.job.scene.estimator = est;
  const Mesh mesh = load_mesh(s.job.model);
  s.tree = build_octree(mesh, s.job.build);
  return s;
}

// Renders `spp` samples in passes of `per_pass`; returns the summed pass seconds (events on the
// GPU), after one warm-up pass that is discarded.
double render_timed(Renderer& r, const Setup& s, uint32_t spp, uint32_t per_pass, uint32_t seed) {
  FrameSettings f = s.job.frame;
  f.seed = seed;
  r.set_frame(s.job.scene, s.job.camera, f);
  r.render_pass(1);  // warm-up (and light cache build)
  r.reset();
  double secs = 0.0;
  while (r.samples_done() < spp) {
    r.render_pass(std::min(per_pass, spp - r.samples_done()));
    secs += r.stats().last_pass_seconds;
  }
  return secs;
}

// The reference: the light-cache estimator with `cache_samples` light samples per leaf (its
// expectation is the shadow-ray estimator's; see render/kernels.h), many samples per pixel.
std::vector<float> reference(Renderer& r, Setup s, uint32_t spp, uint32_t cache_samples,
                             const std::string& path, double& secs) {
  s.job.scene.estimator = LightEstimator::LightCache;
  s.job.scene.light_cache_samples = cache_samples;
  std::vector<float> ref;
  if (!path.empty() && std::filesystem::exists(path)) {
    int w, h;
    ref = read_pfm(path, w, h);
    if (w == s.job.frame.width && h == s.job.frame.height) {
      std::printf("reference: read %s\n", path.c_str());
      secs = 0;
      return ref;
    }
  }
  secs = render_timed(r, s, spp, 256, 0xC0FFEEu);
  r.film().read_mean(ref);
  if (!path.empty()) write_pfm(path, ref, s.job.frame.width, s.job.frame.height);
  std::printf(
      "reference: %u spp, light cache of %u samples per leaf (built in %.3f s), %.1f s -> %s\n",
      spp, cache_samples, r.stats().light_cache_seconds, secs, path.c_str());
  return ref;
}

// Mean scattering events a path of the physical scene, on the host (the integrator's own
// path_step, a grid of pixels, a few samples each).
double mean_scatter_events(const Setup& s, int grid, uint32_t spp) {
  const RenderParams p = make_render_params(
      s.tree.view(), nullptr, s.tree.coverage.empty() ? nullptr : s.tree.coverage.data(), nullptr,
      s.job.scene, s.job.camera, s.job.frame);
  double events = 0;
  for (int gy = 0; gy < grid; ++gy)
    for (int gx = 0; gx < grid; ++gx)
      for (uint32_t k = 0; k < spp; ++k) {
        const int i = (2 * gx + 1) * s.job.frame.width / (2 * grid),
                  j = (2 * gy + 1) * s.job.frame.height / (2 * grid);
        PathState st = path_begin(p, i, j, k);
        while (st.alive) path_step(p, st);
        events += st.volume_bounces;
      }
  return events / (double(grid) * grid * spp);
}

// The cloud benchmark: the solid bunny at r = 0.01 with coverage density, optical
// thickness about 20 across, albedo 0.97, g = 0.85, all bounces (bunny-cloud.json).
// The reference may be rendered in parts (one GPU call has a time limit): each part is an
// independent render of `ref_spp` samples with its own seed, written as cloud-ref-<seed>.pfm;
// `ref_add` lists earlier parts ("FILE:SPP"), averaged in by their spp, so the reference holds
// ref_spp plus their spp samples. With `ref_only` the run stops after writing its part.
struct PhysicalRef {
  uint32_t seed = 0xC0FFEEu;
  std::vector<std::string> add;
  bool only = false;
};

void run_physical(Renderer& r, const std::string& scene, int size, uint32_t ref_spp,
                  const PhysicalRef& pref, const std::string& out_dir, json& out) {
  Setup s = load_setup(scene, 0, size, size, LightEstimator::ShadowRays);
  r.set_octree(s.tree);
  std::printf("\nPhysical cloud: %s, r=%g %s, %u leaves, coverage %s, %dx%d\n", scene.c_str(),
              s.tree.header.resolution, fill_name(s.tree.fill), s.tree.header.leaf_count,
              s.tree.coverage.empty() ? "no" : "yes", size, size);
  // The reference, with its progress (a long render: the rate shows early).
  FrameSettings rf = s.job.frame;
  rf.seed = pref.seed;
  r.set_frame(s.job.scene, s.job.camera, rf);
  r.render_pass(1);
  r.reset();
  double ref_secs = 0;
  while (r.samples_done() < ref_spp) {
    r.render_pass(std::min<uint32_t>(64, ref_spp - r.samples_done()));
    ref_secs += r.stats().last_pass_seconds;
    if (r.samples_done() % 2048 == 0)
      std::printf("reference: %u spp, %.2f s (%.1f Msamples/s)\n", r.samples_done(), ref_secs,
                  double(size) * size * r.samples_done() / ref_secs / 1e6);
  }
  std::vector<float> ref;
  r.film().read_mean(ref);
  write_pfm(out_dir + "/cloud-ref-" + std::to_string(pref.seed) + ".pfm", ref, size, size);
  std::printf("reference part: %u spp, seed %u, in %.2f s (%.1f Msamples/s)\n", ref_spp, pref.seed,
              ref_secs, double(size) * size * ref_spp / ref_secs / 1e6);
  const double part_ref_secs = ref_secs;
  uint64_t total_spp = ref_spp;
  std::vector<double> sum(ref.begin(), ref.end());
  for (double& v : sum) v *= ref_spp;
  for (const std::string& a : pref.add) {
    const size_t colon = a.rfind(':');
    if (colon == std::string::npos) throw Error("--phys-ref-add expects FILE:SPP, got " + a);
    const uint32_t spp = uint32_t(std::stoul(a.substr(colon + 1)));
    int w = 0, h = 0;
    const std::vector<float> part = read_pfm(a.substr(0, colon), w, h);
    if (w != size || h != size) throw Error(a + ": not " + std::to_string(size) + " square");
    for (size_t i = 0; i < sum.size(); ++i) sum[i] += double(part[i]) * spp;
    total_spp += spp;
    std::printf("reference: added %s (%u spp)\n", a.c_str(), spp);
  }
  for (size_t i = 0; i < sum.size(); ++i) ref[i] = float(sum[i] / double(total_spp));
  std::printf("reference: %llu spp in all\n", (unsigned long long)total_spp);
  if (pref.only) {
    out["physical_reference_part"] = {
        {"seed", pref.seed},
        {"spp", ref_spp},
        {"seconds", part_ref_secs},
        {"samples_per_second", double(size) * size * ref_spp / part_ref_secs}};
    return;
  }
  FrameSettings f = s.job.frame;
  f.seed = 7;
  r.set_frame(s.job.scene, s.job.camera, f);
  r.render_pass(1);
  r.reset();
  double secs = 0, t2 = -1, t3 = -1;
  uint32_t s2 = 0, s3 = 0, next = 1;
  json curve;
  std::printf("%8s %12s %12s\n", "spp", "seconds", "relMSE");
  while (r.samples_done() < total_spp / 4) {
    while (r.samples_done() < next) {
      r.render_pass(std::min<uint32_t>(64, next - r.samples_done()));
      secs += r.stats().last_pass_seconds;
    }
    std::vector<float> img;
    r.film().read_mean(img);
    const double e = relative_mse(img, ref);
    std::printf("%8u %12.4f %12.4g\n", r.samples_done(), secs, e);
    curve.push_back({{"spp", r.samples_done()}, {"seconds", secs}, {"relMSE", e}});
    if (t2 < 0 && e <= 1e-2) t2 = secs, s2 = r.samples_done();
    if (t3 < 0 && e <= 1e-3) t3 = secs, s3 = r.samples_done();
    if (next == 64) {
      const auto png = linear_to_srgb8(img, 1.0f);
      write_png_rgba(out_dir + "/cloud-64spp.png", png.data(), size, size);
    }
    if (t3 >= 0) break;
    next *= 2;
  }
  const double events = mean_scatter_events(s, 32, 4);
  std::printf(
      "time to relMSE 1e-2: %.4f s (%u spp); 1e-3: %.4f s (%u spp); %.1f Msamples/s; "
      "%.2f scattering events a path\n",
      t2, s2, t3, s3, double(size) * size * r.samples_done() / secs / 1e6, events);
  // The viewer's rate: 1920x1080, 1 spp a pass.
  s.job.frame.width = 1920;
  s.job.frame.height = 1080;
  r.set_frame(s.job.scene, s.job.camera, s.job.frame);
  for (int i = 0; i < 5; ++i) r.render_pass(1);
  std::vector<double> t;
  for (int i = 0; i < 50; ++i) {
    r.render_pass(1);
    t.push_back(r.stats().last_pass_seconds);
  }
  std::nth_element(t.begin(), t.begin() + 25, t.end());
  std::printf("1920x1080, 1 spp a pass: %.3f ms a pass (median of 50), %.1f passes/s\n",
              t[25] * 1e3, 1.0 / t[25]);
  out["physical"] = {{"scene", scene},
                     {"size", size},
                     {"reference_spp", total_spp},
                     {"reference_part_seconds", part_ref_secs},
                     {"t_1e-2", t2},
                     {"spp_1e-2", s2},
                     {"t_1e-3", t3},
                     {"spp_1e-3", s3},
                     {"samples_per_second", double(size) * size * r.samples_done() / secs},
                     {"scatter_events_per_path", events},
                     {"viewer_ms_per_pass_1080p", t[25] * 1e3},
                     {"curve", curve}};
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines reach a log at once (long runs, timeouts)
  CLI::App app{"octocloud figures"};
  const char* env_assets = std::getenv("OCTOCLOUD_ASSETS");
  const std::string assets = env_assets ? env_assets : OC_ASSET_DIR;
  bool fig8 = false, fig7 = false, estimators = false, throughput = false, blocks = false;
  std::string backend = "auto", out_dir = ".", ref_path,
              dragon_scene = assets + "/scenes/dragon.json";
  std::string bunny_scene = assets + "/scenes/bunny.json";
  uint32_t ref_spp = 65536, fig7_spp = 1000, fig7_ref_spp = 16384, ref_cache = 65536,
           fig7_shadow_spp = 100;
  int size = 1024, fig7_w = 512, fig7_h = 384;
  std::string spp_list = "10,100,1000,5000";
  app.add_flag("--figure8", fig8);
  app.add_flag("--figure7", fig7);
  app.add_flag("--estimators", estimators);
  app.add_flag("--throughput", throughput);
  app.add_flag("--blocks", blocks);
  bool consistency = false;
  app.add_flag("--consistency", consistency,
               "CPU against this backend, by pass size and estimator");
  app.add_option("--backend", backend);
  app.add_option("--out-dir", out_dir);
  app.add_option("--ref", ref_path,
                 "bunny reference PFM (read if present, else rendered and written)");
  app.add_option("--ref-spp", ref_spp);
  app.add_option("--ref-cache-samples", ref_cache,
                 "light samples per leaf of the reference's cache");
  app.add_option("--fig7-shadow-spp", fig7_shadow_spp,
                 "spp of the shadow-ray timing in figure 7 (0 = skip)");
  app.add_option("--size", size, "figure 8 image edge");
  app.add_option("--spp-list", spp_list);
  app.add_option("--fig7-spp", fig7_spp);
  app.add_option("--fig7-ref-spp", fig7_ref_spp);
  app.add_option("--fig7-size", fig7_w);
  app.add_option("--dragon-scene", dragon_scene);
  bool physical = false;
  uint32_t phys_ref_spp = 16384;
  int phys_size = 1024;
  app.add_flag("--physical", physical, "the physical cloud scene (assets/scenes/bunny-cloud.json)");
  app.add_option("--phys-ref-spp", phys_ref_spp);
  app.add_option("--phys-size", phys_size);
  PhysicalRef pref;
  app.add_option("--phys-ref-seed", pref.seed, "seed of this run's reference part");
  app.add_option("--phys-ref-add", pref.add, "earlier reference parts, FILE:SPP (repeatable)");
  app.add_flag("--phys-ref-only", pref.only, "stop after writing the reference part");
  CLI11_PARSE(app, argc, argv);
  fig7_h = fig7_w * 3 / 4;
  try {
    std::string note;
    auto r = make_renderer(parse_backend(backend), &note);
    std::printf("%s\n", note.c_str());
    json out;
    out["device"] = r->device_name();
    out["backend"] = backend_name(r->backend());
    if (ref_path.empty()) ref_path = out_dir + "/bunny-ref.pfm";

    if (fig8 || estimators) {
      Setup s = load_setup(bunny_scene, 0.02, size, size, LightEstimator::ShadowRays);
      r->set_octree(s.tree);
      double ref_secs = 0;
      const std::vector<float> ref = reference(*r, s, ref_spp, ref_cache, ref_path, ref_secs);
      out["bunny_reference"] = {
          {"spp", ref_spp}, {"seconds", ref_secs}, {"size", size}, {"cache_samples", ref_cache}};
      if (fig8) {
        std::printf("\nFigure 8: bunny r=0.02, %dx%d, shadow-ray estimator and light cache\n", size,
                    size);
        std::printf("%-10s %8s %12s %12s %12s %12s\n", "estimator", "spp", "seconds", "relMSE",
                    "Msamples/s", "vs report");
        const double report[] = {8.939, 82.844, 822.152, 4114.15};
        for (LightEstimator est : {LightEstimator::ShadowRays, LightEstimator::LightCache}) {
          s.job.scene.estimator = est;
          int k = 0;
          std::stringstream list(spp_list);
          std::string item;
          while (std::getline(list, item, ',')) {
            const uint32_t spp = uint32_t(std::stoul(item));
            const double secs =
                render_timed(*r, s, spp, std::max<uint32_t>(1, std::min<uint32_t>(spp, 50)), 1);
            std::vector<float> img;
            r->film().read_mean(img);
            const double e = relative_mse(img, ref);
            const double rep = k < 4 ? report[k] : 0.0;
            std::printf("%-10s %8u %12.4f %12.4g %12.1f %11.0fx\n",
                        est == LightEstimator::ShadowRays ? "shadow" : "cache", spp, secs, e,
                        double(size) * size * spp / secs / 1e6, rep > 0 ? rep / secs : 0.0);
            out["figure8"].push_back(
                {{"estimator", est == LightEstimator::ShadowRays ? "shadow" : "cache"},
                 {"spp", spp},
                 {"seconds", secs},
                 {"relMSE", e},
                 {"light_cache_seconds", r->stats().light_cache_seconds}});
            if (spp == 1000) {
              const auto png = linear_to_srgb8(img, 1.0f);
              write_png_rgba(out_dir + "/bunny-1000spp-" +
                                 (est == LightEstimator::ShadowRays ? "shadow" : "cache") + ".png",
                             png.data(), size, size);
            }
            ++k;
          }
        }
      }
      if (estimators) {
        std::printf("\nEstimators: time to reach relMSE 1e-3 and 1e-4 (bunny r=0.02, %dx%d)\n",
                    size, size);
        for (LightEstimator est : {LightEstimator::ShadowRays, LightEstimator::LightCache}) {
          s.job.scene.estimator = est;
          FrameSettings f = s.job.frame;
          f.seed = 4242;
          r->set_frame(s.job.scene, s.job.camera, f);
          r->render_pass(1);
          const double cache = r->stats().light_cache_seconds;
          r->reset();
          double secs = 0, t3 = -1, t4 = -1;
          uint32_t next = 1;
          json curve;
          while (r->samples_done() < 8192) {
            const uint32_t step = next - r->samples_done();
            r->render_pass(step);
            secs += r->stats().last_pass_seconds;
            std::vector<float> img;
            r->film().read_mean(img);
            const double e = relative_mse(img, ref);
            curve.push_back({{"spp", r->samples_done()}, {"seconds", secs}, {"relMSE", e}});
            if (t3 < 0 && e <= 1e-3) t3 = secs;
            if (t4 < 0 && e <= 1e-4) t4 = secs;
            if (t4 >= 0) break;
            next *= 2;
          }
          const char* name = est == LightEstimator::ShadowRays ? "shadow" : "cache";
          std::printf(
              "%-8s cache build %.4f s; relMSE 1e-3 after %.4f s, 1e-4 after %.4f s (-1: not "
              "reached by %u spp)\n",
              name, cache, t3, t4, r->samples_done());
          out["estimators"][name] = {
              {"t_1e-3", t3}, {"t_1e-4", t4}, {"cache_seconds", cache}, {"curve", curve}};
        }
        // Bias: both estimators at the same high spp; with no bias each relMSE is its noise,
        // which is about the relMSE at N spp times N / 4096.
        for (LightEstimator est : {LightEstimator::ShadowRays, LightEstimator::LightCache}) {
          s.job.scene.estimator = est;
          const double secs = render_timed(*r, s, 4096, 256, 999);
          std::vector<float> img;
          r->film().read_mean(img);
          const double e = relative_mse(img, ref);
          const char* name = est == LightEstimator::ShadowRays ? "shadow" : "cache";
          std::printf("%-8s 4096 spp: relMSE %.4g in %.3f s (bias + noise against the reference)\n",
                      name, e, secs);
          out["estimators"][name]["relMSE_4096"] = e;
          out["estimators"][name]["seconds_4096"] = secs;
        }
      }
    }

    if (fig7) {
      std::printf(
          "\nFigure 7: dragon (full model), %dx%d; light cache: %u spp, shadow rays: %u spp; "
          "reference %u spp\n",
          fig7_w, fig7_h, fig7_spp, fig7_shadow_spp, fig7_ref_spp);
      std::printf("%7s %9s %9s %10s %9s %11s %11s %11s %11s %9s\n", "r", "build s", "nodes",
                  "bytes", "leaves", "cache s", "cache rMSE", "shadow s", "shad. rMSE",
                  "vs report");
      const double rs[] = {1.0, 0.3, 0.1, 0.03, 0.015, 0.005};
      const double report[] = {318.561, 567.832, 1265.2, 1980.62, 2015.06, 0};
      RenderJob base;
      load_scene_file(dragon_scene, base);
      const Mesh mesh = load_mesh(base.model);
      for (int i = 0; i < 6; ++i) {
        Setup s;
        s.job = base;
        s.job.build.resolution = rs[i];
        s.job.frame.width = fig7_w;
        s.job.frame.height = fig7_h;
        s.tree = build_octree(mesh, s.job.build);
        r->set_octree(s.tree);
        double ref_secs = 0;
        char name[64];
        std::snprintf(name, sizeof name, "/dragon-ref-r%g.pfm", rs[i]);
        const std::vector<float> ref = reference(*r, s, fig7_ref_spp, 16384, "", ref_secs);
        s.job.scene.estimator = LightEstimator::LightCache;
        const double secs = render_timed(*r, s, fig7_spp, 50, 1);
        std::vector<float> img;
        r->film().read_mean(img);
        const double e = relative_mse(img, ref);
        if (i == 3 || i == 5) {
          const auto png = linear_to_srgb8(img, 1.0f);
          std::snprintf(name, sizeof name, "/dragon-r%g.png", rs[i]);
          write_png_rgba(out_dir + name, png.data(), fig7_w, fig7_h);
        }
        double shadow_secs = 0, shadow_e = 0;
        if (fig7_shadow_spp > 0) {
          s.job.scene.estimator = LightEstimator::ShadowRays;
          shadow_secs = render_timed(*r, s, fig7_shadow_spp, 50, 1);
          r->film().read_mean(img);
          shadow_e = relative_mse(img, ref);
        }
        std::printf("%7g %9.4f %9u %10zu %9u %11.4f %11.4g %11.4f %11.4g %8.0fx\n", rs[i],
                    s.tree.build_seconds, s.tree.header.node_count, s.tree.bytes(),
                    s.tree.header.leaf_count, secs, e, shadow_secs, shadow_e,
                    report[i] > 0 ? report[i] / secs : 0.0);
        out["figure7"].push_back({{"r", rs[i]},
                                  {"build_seconds", s.tree.build_seconds},
                                  {"nodes", s.tree.header.node_count},
                                  {"leaves", s.tree.header.leaf_count},
                                  {"bytes", s.tree.bytes()},
                                  {"cache_seconds", secs},
                                  {"cache_spp", fig7_spp},
                                  {"cache_relMSE", e},
                                  {"shadow_seconds", shadow_secs},
                                  {"shadow_spp", fig7_shadow_spp},
                                  {"shadow_relMSE", shadow_e},
                                  {"ref_spp", fig7_ref_spp},
                                  {"ref_seconds", ref_secs},
                                  {"light_cache_seconds", r->stats().light_cache_seconds}});
      }
    }

    if (consistency) {
      // Same scene, seed and spp on the CPU reference and on this backend, with several pass
      // sizes: pixels that differ and the largest difference, per estimator and scene.
      auto cpu = make_cpu_renderer();
      for (const char* scene : {"bunny-glass.json", "bunny.json"}) {
        Setup s = load_setup(assets + "/scenes/" + scene, 0.02, 96, 72, LightEstimator::ShadowRays);
        for (LightEstimator est : {LightEstimator::ShadowRays, LightEstimator::LightCache}) {
          s.job.scene.estimator = est;
          std::vector<float> ref;
          cpu->set_octree(s.tree);
          cpu->set_frame(s.job.scene, s.job.camera, s.job.frame);
          for (int k = 0; k < 16; ++k) cpu->render_pass(1);
          cpu->film().read_mean(ref);
          r->set_octree(s.tree);
          for (uint32_t pass : {1u, 4u, 16u}) {
            r->set_frame(s.job.scene, s.job.camera, s.job.frame);
            r->reset();  // the same frame for each pass size: start from no samples
            while (r->samples_done() < 16) r->render_pass(pass);
            std::vector<float> img;
            r->film().read_mean(img);
            size_t differ = 0;
            double worst = 0;
            for (size_t i = 0; i < img.size(); ++i) {
              const double d = std::fabs(double(img[i]) - ref[i]);
              differ += d > 1e-5 * (1.0 + std::fabs(ref[i]));
              worst = std::max(worst, d);
            }
            std::printf(
                "consistency %-16s %-6s pass %2u: %zu of %zu values differ, max %.4g, relMSE %.3g, "
                "dropped %.0f\n",
                scene, est == LightEstimator::ShadowRays ? "shadow" : "cache", pass, differ,
                img.size(), worst, relative_mse(img, ref), r->film().dropped_samples());
          }
        }
      }
    }

    if (throughput || blocks) {
      Setup s = load_setup(bunny_scene, 0.02, 1920, 1080, LightEstimator::ShadowRays);
      r->set_octree(s.tree);
      if (throughput) {
        std::printf(
            "\nThroughput: bunny r=0.02, 1 spp per pass (median of 50 passes after warm-up)\n");
        std::printf("%-10s %-8s %12s %14s %14s\n", "size", "est", "ms/pass", "passes/s",
                    "Msamples/s");
        for (auto [w, h] :
             std::vector<std::pair<int, int>>{{1920, 1080}, {1280, 720}, {1024, 1024}}) {
          s.job.frame.width = w;
          s.job.frame.height = h;
          for (LightEstimator est : {LightEstimator::ShadowRays, LightEstimator::LightCache}) {
            s.job.scene.estimator = est;
            r->set_frame(s.job.scene, s.job.camera, s.job.frame);
            for (int i = 0; i < 5; ++i) r->render_pass(1);
            std::vector<double> t;
            for (int i = 0; i < 50; ++i) {
              r->render_pass(1);
              t.push_back(r->stats().last_pass_seconds);
            }
            std::nth_element(t.begin(), t.begin() + 25, t.end());
            const double med = t[25];
            const char* en = est == LightEstimator::ShadowRays ? "shadow" : "cache";
            std::printf("%4dx%-5d %-8s %12.3f %14.1f %14.1f\n", w, h, en, med * 1e3, 1.0 / med,
                        double(w) * h / med / 1e6);
            out["throughput"].push_back(
                {{"width", w}, {"height", h}, {"estimator", en}, {"ms_per_pass", med * 1e3}});
          }
          uint64_t steps = 0;
          const double ts = r->time_primary_traversal(20, steps);
          std::printf(
              "%4dx%-5d primary traversal: %.1f M rays/s, %.2f G steps/s (%.1f steps/ray)\n", w, h,
              20.0 * w * h / ts / 1e6, double(steps) / ts / 1e9, double(steps) / (20.0 * w * h));
          out["traversal"].push_back({{"width", w},
                                      {"height", h},
                                      {"rays_per_s", 20.0 * w * h / ts},
                                      {"steps_per_s", double(steps) / ts}});
        }
      }
      if (blocks) {
        std::printf(
            "\nBlock size sweep (needs a fresh process per size: set OC_CUDA_BLOCK); current: %s\n",
            std::getenv("OC_CUDA_BLOCK") ? std::getenv("OC_CUDA_BLOCK") : "default");
        s.job.frame.width = 1024;
        s.job.frame.height = 1024;
        for (LightEstimator est : {LightEstimator::ShadowRays, LightEstimator::LightCache}) {
          s.job.scene.estimator = est;
          const double secs = render_timed(*r, s, 100, 50, 1);
          std::printf("design %s block %s %-8s 100 spp 1024^2: %.4f s\n",
                      std::getenv("OC_CUDA_DESIGN") ? std::getenv("OC_CUDA_DESIGN") : "megakernel",
                      std::getenv("OC_CUDA_BLOCK") ? std::getenv("OC_CUDA_BLOCK") : "default",
                      est == LightEstimator::ShadowRays ? "shadow" : "cache", secs);
        }
      }
    }
    if (physical)
      run_physical(*r, assets + "/scenes/bunny-cloud.json", phys_size, phys_ref_spp, pref, out_dir,
                   out);
    std::ofstream(out_dir + "/figures.json") << out.dump(2) << "\n";
  } catch (const Error& e) {
    std::fprintf(stderr, "oc_figures: %s\n", e.what());
    return 1;
  }
  return 0;
}
