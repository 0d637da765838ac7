// Light-cache build time and error (BENCHMARKS.md, "Light cache"): for a scene's model at each
// resolution and fill, the caches of K light samples per leaf, timed on the chosen backend: the
// exact cache (independent random points: what renders used before) and the stratified cache
// (render/kernels.h, LightCacheKernel) at each level the viewer's progressive build hands out
// (1, 4, 16, ... points a leaf, then K; a level's time there is the sum of the times up to it
// less the levels' overlap, as each level adds its points to the one before), against the exact
// cache with --ref-samples (the reference, another seed). Errors: relMSE of the cache values,
//   sum over leaves (c - ref)^2 / (ref^2 + (0.1 mean(ref))^2) / leaves,
// and relMSE (docs/method.md, section 6) of an image rendered with the cache estimator at --spp
// against the same image (same seed, same pixel samples) rendered with the reference cache, so
// that only the cache differs. Prints a line per case and optionally writes JSON.
//
//   oc_light_cache_bench [--backend cpu|cuda] [--scene FILE] [--model FILE]
//                        [--res 0.02,0.01,0.004] [--fill shell,solid] [--samples 64]
//                        [--ref-samples 4096] [--ref-method exact|stratified] [--size 320x240]
//                        [--spp 4]
//                        [--repeats 3] [--no-first-image] [--json OUT]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/image_io.h"
#include "app/render_job.h"
#include "app/renderer_factory.h"
#include "base/check.h"
#include "octree/build.h"
#include "render/light_cache_build.h"
#include "render/renderer.h"

namespace {

using namespace oc;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

double cache_relmse(const std::vector<float>& c, const std::vector<float>& ref) {
  OC_CHECK_EQ(c.size(), ref.size());
  double mean = 0.0;
  for (float r : ref) mean += r;
  mean /= double(std::max<size_t>(1, ref.size()));
  const double floor2 = (0.1 * mean) * (0.1 * mean);
  double sum = 0.0;
  for (size_t i = 0; i < c.size(); ++i) {
    const double d = double(c[i]) - double(ref[i]);
    sum += d * d / (double(ref[i]) * double(ref[i]) + floor2);
  }
  return sum / double(std::max<size_t>(1, c.size()));
}

struct Built {
  std::vector<float> cache, image;
  double seconds = 0.0;  // best of the repeats
};

Built build_and_render(Renderer& r, const RenderJob& job, uint32_t samples, uint32_t spp,
                       int repeats, LightCacheMethod method, uint32_t seed) {
  r.set_light_cache_method(method);
  RenderJob seeded = job;
  seeded.frame.seed = seed;
  Scene scene = job.scene;
  scene.estimator = LightEstimator::LightCache;
  scene.light_cache_samples = samples;
  Built b;
  b.seconds = 1e30;
  for (int i = 0; i < std::max(1, repeats); ++i) {
    // A changed light radius invalidates the cache; then the scene as asked builds it again.
    Scene other = scene;
    other.light_radius = scene.light_radius * 0.5f + 1e-3f;
    r.set_frame(other, seeded.camera, seeded.frame);
    r.set_frame(scene, seeded.camera, seeded.frame);
    r.prepare_light_cache();
    b.seconds = std::min(b.seconds, r.stats().light_cache_seconds);
  }
  r.read_light_cache(b.cache);
  if (spp > 0) {
    r.set_frame(scene, job.camera, job.frame);  // the image's own seed: only the cache differs
    r.set_light_cache(b.cache, scene, LightCacheReport{}, b.seconds);
    r.reset();
    r.render_pass(spp);
    r.film().read_mean(b.image);
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string backend = "cpu", scene_path, model, res = "0.02,0.01,0.004", fills = "shell,solid";
    std::string size = "320x240", json_out;
    uint32_t samples = 64, ref_samples = 4096, spp = 4;
    int repeats = 3;
    bool first_image = true;
    LightCacheMethod ref_method = LightCacheMethod::Exact;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw Error(a + " needs a value");
        return argv[++i];
      };
      if (a == "--backend")
        backend = next();
      else if (a == "--scene")
        scene_path = next();
      else if (a == "--model")
        model = next();
      else if (a == "--res")
        res = next();
      else if (a == "--fill")
        fills = next();
      else if (a == "--samples")
        samples = uint32_t(std::stoul(next()));
      else if (a == "--ref-samples")
        ref_samples = uint32_t(std::stoul(next()));
      else if (a == "--ref-method") {
        const std::string m = next();
        if (m != "exact" && m != "stratified") throw Error("--ref-method: exact or stratified");
        ref_method = m == "exact" ? LightCacheMethod::Exact : LightCacheMethod::Stratified;
      } else if (a == "--no-first-image")
        first_image = false;
      else if (a == "--size")
        size = next();
      else if (a == "--spp")
        spp = uint32_t(std::stoul(next()));
      else if (a == "--repeats")
        repeats = std::stoi(next());
      else if (a == "--json")
        json_out = next();
      else
        throw Error("unknown argument " + a + " (see the comment at the top of the source)");
    }
    RenderJob job;
    if (scene_path.empty()) scene_path = std::string(OC_ASSET_DIR) + "/scenes/bunny.json";
    load_scene_file(scene_path, job);
    if (!model.empty()) job.model = model;
    int w = 0, h = 0;
    if (std::sscanf(size.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0)
      throw Error("--size expects WxH");
    job.frame.width = w;
    job.frame.height = h;
    std::string note;
    std::unique_ptr<Renderer> r = make_renderer(parse_backend(backend), &note);
    std::printf("# %s; device %s; model %s; K = %u, reference K = %u; image %dx%d at %u spp\n",
                note.c_str(), r->device_name().c_str(), job.model.c_str(), samples, ref_samples, w,
                h, spp);
    const Mesh mesh = load_mesh(job.model);
    nlohmann::json rows = nlohmann::json::array();
    for (const std::string& f : split(fills)) {
      for (const std::string& rs : split(res)) {
        BuildOptions o = job.build;
        o.resolution = std::stod(rs);
        o.fill = parse_fill(f);
        const auto t0 = std::chrono::steady_clock::now();
        const Octree tree = build_octree(mesh, o);
        const double build_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // A resolution change in the viewer, to its first image: the octree build, the upload,
        // then the first 1-spp pass, with the cache made first (the renderer's own build, as
        // before) or deferred (shadow rays until the cache arrives, as the CPU viewer does now).
        for (int mode = 0; mode < (first_image ? 2 : 0); ++mode) {
          const bool deferred = mode == 1;
          const char* name =
              deferred ? "deferred cache, shadow rays" : "cache first, the renderer's own build";
          Scene scene = job.scene;
          scene.estimator = LightEstimator::LightCache;
          scene.light_cache_samples = samples;
          const auto t1 = std::chrono::steady_clock::now();
          r->set_light_cache_deferred(deferred);
          r->set_octree(tree);
          r->set_frame(scene, job.camera, job.frame);
          r->render_pass(1);
          const double first_s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
          std::printf(
              "%-5s r=%-6s resolution change to the first image (%s): octree %.3f s + "
              "upload, cache and first pass %.3f s = %.3f s\n",
              f.c_str(), rs.c_str(), name, build_s, first_s, build_s + first_s);
          rows.push_back({{"fill", f},
                          {"resolution", o.resolution},
                          {"first_image", name},
                          {"octree_seconds", build_s},
                          {"upload_cache_pass_seconds", first_s}});
        }
        r->set_light_cache_deferred(false);
        r->set_octree(tree);
        // The reference: another seed than the caches measured, so that its own noise counts.
        const uint32_t ref_seed = job.frame.seed + 7919u;
        const Built ref = build_and_render(*r, job, ref_samples, spp, 1, ref_method, ref_seed);
        const char* ref_name = ref_method == LightCacheMethod::Exact ? "exact" : "stratified";
        std::printf("%-5s r=%-6s leaves %8u  reference (%s, K=%u, seed %u) %.3f s\n", f.c_str(),
                    rs.c_str(), tree.header.leaf_count, ref_name, ref_samples, ref_seed,
                    ref.seconds);
        struct Variant {
          LightCacheMethod method;
          uint32_t samples;
        };
        std::vector<Variant> variants{{LightCacheMethod::Exact, samples}};
        for (uint32_t k : light_cache_levels(samples))
          variants.push_back({LightCacheMethod::Stratified, k});
        double exact_seconds = 0.0;
        for (const Variant& v : variants) {
          const Built b =
              build_and_render(*r, job, v.samples, spp, repeats, v.method, job.frame.seed);
          const double c_err = cache_relmse(b.cache, ref.cache);
          const double i_err = spp > 0 ? relative_mse(b.image, ref.image) : 0.0;
          const std::string name = v.method == LightCacheMethod::Exact ? "exact" : "stratified";
          if (v.method == LightCacheMethod::Exact) exact_seconds = b.seconds;
          std::printf(
              "%-5s r=%-6s %-10s K=%-5u %9.4f s (%6.2fx faster than exact K=%u)  cache relMSE "
              "%.3e  image relMSE %.3e\n",
              f.c_str(), rs.c_str(), name.c_str(), v.samples, b.seconds,
              exact_seconds / std::max(1e-9, b.seconds), samples, c_err, i_err);
          std::fflush(stdout);
          rows.push_back({{"fill", f},
                          {"resolution", o.resolution},
                          {"leaves", tree.header.leaf_count},
                          {"method", name},
                          {"samples", v.samples},
                          {"seconds", b.seconds},
                          {"reference_samples", ref_samples},
                          {"reference_method", ref_name},
                          {"reference_seconds", ref.seconds},
                          {"cache_relmse", c_err},
                          {"image_relmse", i_err}});
        }
        r->set_light_cache_method(LightCacheMethod::Stratified);
      }
    }
    if (!json_out.empty()) {
      std::ofstream out(json_out);
      out << nlohmann::json{{"backend", backend}, {"device", r->device_name()},
                            {"model", job.model}, {"image", {w, h}},
                            {"spp", spp},         {"rows", rows}}
                 .dump(2)
          << "\n";
      if (!out) throw Error("cannot write " + json_out);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "oc_light_cache_bench: " << e.what() << "\n";
    return 1;
  }
}
