// `octocloud render`: load, build, render progressively, write the image and the figures.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/atomic_file.h"
#include "app/cli.h"
#include "app/image_io.h"
#include "app/progress.h"
#include "app/renderer_factory.h"
#include "base/check.h"
#include "mesh/input_limits.h"
#include "render/cpu_device.h"
#include "render/light_cache_build.h"

namespace oc {

namespace {

nlohmann::json vec_json(const Vec3& v) {
  return {v.x, v.y, v.z};
}
nlohmann::json vec_json(const Vec3d& v) {
  return {v.x, v.y, v.z};
}

// Interrupts (SIGINT, SIGTERM). Before the first pass there is nothing to keep: the process ends
// at once. While rendering, the first one lets the pass in flight finish, the accumulation is
// written and the exit code is 130; a second one ends the process at once.
std::atomic<int> g_phase{0};  // 0: before rendering, 1: rendering or writing
std::atomic<int> g_signals{0};
static_assert(std::atomic<int>::is_always_lock_free, "used from a signal handler");

extern "C" void on_interrupt(int sig) {
  const int n = g_signals.fetch_add(1) + 1;
  if (g_phase.load() == 0 || n >= 2) {
    const char* msg = g_phase.load() == 0
                          ? "\noctocloud: interrupted before rendering; nothing written\n"
                          : "\noctocloud: interrupted again; exiting at once\n";
    ssize_t ignored = ::write(2, msg, std::strlen(msg));
    (void)ignored;
    ::_exit(128 + (sig == SIGTERM ? 2 : sig));  // 130 for both
  }
  const char* msg =
      "\noctocloud: interrupted; finishing the pass in flight and writing the image (again to exit "
      "at once)\n";
  ssize_t ignored = ::write(2, msg, std::strlen(msg));
  (void)ignored;
}

struct InterruptHandlers {
  struct sigaction old_int {
  }, old_term{};
  InterruptHandlers() {
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~InterruptHandlers() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    g_phase = 0;
    g_signals = 0;
  }
};

// Image buffers of a render: the accumulation (float4 a pixel) and the read-back and PNG copies,
// on the host and for CUDA on the device.
uint64_t frame_bytes(const RenderJob& job) {
  return uint64_t(job.frame.width) * uint64_t(job.frame.height) * 64u;
}

}  // namespace

int run_render(const RenderFlags& f) {
  InterruptHandlers interrupts;
  RenderJob job = make_job(f);
  if (job.out.empty()) throw Error("render needs --out FILE (.png or .pfm)");
  {  // fail on an unwritable or unsupported output before the work; nothing is created yet
    if (image_format_of(job.out) == ImageFormat::Unknown)
      throw Error(printable_path(job.out) + ": unsupported image format (use .png or .pfm)");
    check_writable(job.out);
    if (!job.stats.empty()) check_writable(job.stats);
  }
  // The backend first, so that --backend cuda without a device fails before any work.
  std::string note;
  auto renderer = make_renderer(job.backend, &note);
  const Mesh mesh = load_mesh(job.model, read_limits_for_budget(job.max_memory_mb));
  // The build holds the mesh and its normalised copy (double precision) while it runs.
  fit_octree_budget(job.build, job.max_memory_mb, mesh_bytes(mesh) + mesh.positions.size() * 24u,
                    frame_bytes(job));
  ProgressBar build_bar("octree");
  job.build.progress = [&](float x) { build_bar.update(x * 100.0, 100.0); };
  const Octree tree = build_octree(mesh, job.build);
  build_bar.finish();
  std::cerr << "octree: depth " << tree.header.depth << ", " << tree.header.node_count << " nodes, "
            << tree.header.leaf_count << " leaves, " << tree.bytes() << " bytes, built in "
            << tree.build_seconds << " s\n";

  std::cerr << note << "\n";  // after the input is known good: an error stays one line
  // The exact light cache costs leaves x samples shadow traversals up front; shadow rays cost
  // about one traversal per voxel a path passes (~10 a path) per sample. Where the cache would cost
  // more than the whole render's shadow rays (a fine resolution, a small image), shadow rays give
  // the same expectation for less: used unless --light-cache on insists.
  std::string estimator_reason = "as asked";
  if (reads_light_cache(job.scene)) {
    const double cache_cost =
        double(tree.header.leaf_count) * std::max<uint32_t>(1, job.scene.light_cache_samples);
    const double shadow_cost = double(job.frame.width) * job.frame.height * job.spp * 10.0;
    if (cache_cost > shadow_cost && !job.light_cache_forced) {
      job.scene.estimator = LightEstimator::ShadowRays;
      std::ostringstream m;
      m << "shadow rays: the light cache (" << tree.header.leaf_count << " leaves x "
        << job.scene.light_cache_samples
        << " samples) would cost more than this render's shadow rays (--light-cache on forces it)";
      estimator_reason = m.str();
      std::cerr << "light: " << estimator_reason << "\n";
    }
  }
  if (reads_light_cache(job.scene)) {
    // The cache: a float per leaf and, while it is built, one per leaf per chunk of samples.
    const double cache_bytes = double(tree.header.leaf_count) * 4.0 +
                               LightCacheBuilder<CpuDevice>::scratch_bytes(tree.header, job.scene);
    const uint32_t samples = std::max<uint32_t>(1, job.scene.light_cache_samples);
    const double used = double(mesh_bytes(mesh)) + double(tree.bytes()) +
                        double(tree.coverage_bytes()) + double(frame_bytes(job));
    if (used + cache_bytes > job.max_memory_mb * 1048576.0) {
      std::ostringstream m;
      m << "the light cache (" << tree.header.leaf_count << " leaves x " << samples
        << " samples) needs " << mib_text(cache_bytes) << ", more than the "
        << mib_text(std::max(0.0, job.max_memory_mb * 1048576.0 - used)) << " that --max-memory-mb "
        << job.max_memory_mb
        << " leaves after the mesh, the octree and the images (lower cloud.light_cache_samples or "
           "use --light-cache off)";
      throw Error(m.str());
    }
  }
  renderer->set_octree(tree);
  renderer->set_frame(job.scene, job.camera, job.frame);

  // Passes of a few samples each: a progress bar, bounded work per call, and the points where
  // an interrupt or a checkpoint takes the accumulation.
  const double pixels = double(job.frame.width) * job.frame.height;
  const uint32_t per_pass = renderer->backend() == Backend::Cuda
                                ? std::max<uint32_t>(1, uint32_t(std::min(64.0, 4e7 / pixels)))
                                : std::max<uint32_t>(1, uint32_t(std::min(16.0, 2e5 / pixels)));
  std::vector<float> rgb;
  double seconds = 0;
  auto write_outputs = [&](bool interrupted, bool checkpoint) {
    const uint32_t spp = renderer->samples_done();
    renderer->film().read_mean(rgb);
    float png_scale = job.exposure;
    if (job.frame.aov == Aov::Count || job.frame.aov == Aov::OpticalDepth) {
      // counts and optical depths to grey: the image's largest value is white
      const float m = *std::max_element(rgb.begin(), rgb.end());
      png_scale = m > 0.0f ? 1.0f / m : 1.0f;
    } else if (job.frame.aov == Aov::Transmittance) {
      png_scale = 1.0f;
    }
    write_image(job.out, rgb, job.frame.width, job.frame.height, png_scale);
    const double sps = seconds > 0 ? pixels * spp / seconds : 0.0;
    if (!job.stats.empty()) {
      nlohmann::json s;
      s["backend"] = backend_name(renderer->backend());
      s["device"] = renderer->device_name();
      s["width"] = job.frame.width;
      s["height"] = job.frame.height;
      s["spp"] = spp;
      s["spp_requested"] = job.spp;
      s["interrupted"] = interrupted;
      s["checkpoint"] = checkpoint;
      s["aov"] = enum_name(kAovNames, job.frame.aov);
      s["seed"] = job.frame.seed;
      s["jitter"] = job.frame.jitter;
      s["render_seconds"] = seconds;
      s["samples_per_second"] = sps;
      s["dropped_samples"] = renderer->film().dropped_samples();
      s["light_estimator"] = enum_name(kEstimatorNames, job.scene.estimator);
      s["light_estimator_reason"] = estimator_reason;
      s["light_cache_seconds"] = renderer->stats().light_cache_seconds;
      s["max_memory_mb"] = job.max_memory_mb;
      s["alpha"] = job.scene.alpha;
      s["threshold"] = job.scene.threshold;
      s["medium"] = {{"model", enum_name(kCloudModelNames, job.scene.model)},
                     {"sigma_t", job.scene.sigma_t},
                     {"albedo", vec_json(job.scene.cloud_albedo)},
                     {"g", job.scene.g},
                     {"density", enum_name(kDensityNames, job.scene.density)},
                     {"max_volume_bounces", job.scene.max_volume_bounces}};
      s["model"] = job.model;
      s["camera"] = {{"eye", vec_json(job.camera.eye)},
                     {"target", vec_json(job.camera.target)},
                     {"up", vec_json(job.camera.up)},
                     {"fov_y_deg", job.camera.fov_y_deg}};
      s["octree"] = {{"resolution", tree.header.resolution},
                     {"fill", fill_name(tree.fill)},
                     {"depth", tree.header.depth},
                     {"nodes", tree.header.node_count},
                     {"leaves", tree.header.leaf_count},
                     {"bytes", tree.bytes()},
                     {"coverage_bytes", tree.coverage_bytes()},
                     {"build_seconds", tree.build_seconds},
                     {"root_min", vec_json(tree.header.root_min)},
                     {"root_size", tree.header.root_size}};
      // Invalid UTF-8 (a model path from a scene file) is replaced, not a throw mid-write.
      const std::string text =
          s.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
      write_file_atomic(job.stats, text.data(), text.size());
    }
    return sps;
  };

  ProgressBar bar("render");
  const auto t0 = std::chrono::steady_clock::now();
  auto last_checkpoint = t0;
  g_phase = 1;  // from here an interrupt keeps the samples
  while (renderer->samples_done() < job.spp && g_signals.load() == 0) {
    renderer->render_pass(std::min(per_pass, job.spp - renderer->samples_done()));
    bar.update(renderer->samples_done(), job.spp);
    const auto now = std::chrono::steady_clock::now();
    if (job.checkpoint_seconds > 0 && renderer->samples_done() < job.spp && g_signals.load() == 0 &&
        std::chrono::duration<double>(now - last_checkpoint).count() >= job.checkpoint_seconds) {
      seconds = std::chrono::duration<double>(now - t0).count();
      write_outputs(false, true);
      std::cerr << (bar.enabled() ? "\n" : "") << "checkpoint: " << renderer->samples_done()
                << " spp written to " << printable_path(job.out) << "\n";
      last_checkpoint = std::chrono::steady_clock::now();
    }
  }
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish();
  const bool interrupted = g_signals.load() > 0;
  const double sps = write_outputs(interrupted, false);
  std::cerr << "rendered " << job.frame.width << "x" << job.frame.height << " at "
            << renderer->samples_done() << " spp"
            << (interrupted ? " (interrupted; " + std::to_string(job.spp) + " asked)"
                            : std::string())
            << " in " << seconds << " s (" << sps / 1e6 << " M samples/s)\n";
  std::cout << job.out << "\n";
  if (interrupted) {
    std::cerr << "octocloud: interrupted at " << renderer->samples_done() << " of " << job.spp
              << " spp; wrote " << printable_path(job.out)
              << (job.stats.empty() ? "" : " and " + printable_path(job.stats)) << "\n";
    return 130;
  }
  return 0;
}

}  // namespace oc
