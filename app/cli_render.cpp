// `octocloud render`: load, build, render progressively, write the image and the figures.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/atomic_file.h"
#include "app/backend_octree.h"
#include "app/cli.h"
#include "app/frame_pattern.h"
#include "app/image_io.h"
#include "app/noise_estimate.h"
#include "app/progress.h"
#include "app/render_part.h"
#include "app/render_plan.h"
#include "app/renderer_factory.h"
#include "app/settings_json.h"
#include "app/temporary_folder.h"
#include "app/turntable.h"
#include "app/video_encode.h"
#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

namespace {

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
    remove_temporaries_now();  // a file being written is left half-done: remove it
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

constexpr long long kMaxTurntableFrames = 100000;

}  // namespace

int run_render(const RenderFlags& f) {
  InterruptHandlers interrupts;
  RenderJob job = make_job(f);
  if (job.out.empty()) throw Error("render needs --out FILE (.png, .pfm or .exr)");
  const bool turntable = f.o_turntable && f.o_turntable->count();
  // A part of a split render (app/render_part.h): a band of rows and/or a range of samples. The
  // whole render's figures (size, --spp) stay in the job: they choose the light estimator and the
  // CPU's samples per pass, so that every part renders its pixels as the whole render would.
  const bool part = !f.tile.empty() || !f.spp_range.empty();
  if (part && turntable) throw Error("--tile and --spp-range do not go with --turntable");
  TileSpec tile;
  if (!f.tile.empty()) {
    tile = parse_tile(f.tile);
    tile_rows(tile, job.frame.height, job.frame.row_begin, job.frame.rows);
  }
  SampleRange range{0, job.spp};
  if (!f.spp_range.empty()) {
    range = parse_spp_range(f.spp_range);
    if (f.o_spp && f.o_spp->count()) {
      if (range.end > job.spp)
        throw Error("--spp-range " + f.spp_range + " goes past --spp " + std::to_string(job.spp) +
                    " (the whole render's samples)");
    } else {
      job.spp = range.end;  // the whole render: at least the samples up to B
    }
    job.frame.first_sample = range.begin;
  }
  const uint32_t spp_todo = range.end - range.begin;
  FramePattern frames;
  std::string ffmpeg;
  std::string frames_dir;  // a turntable's frames' folder to make before the first frame
  if (turntable) {         // the pattern, the frame count and ffmpeg before any work
    if (f.turntable < 1 || f.turntable > kMaxTurntableFrames)
      throw Error("--turntable must be a number of frames between 1 and " +
                  std::to_string(kMaxTurntableFrames) + ", got " + std::to_string(f.turntable));
    if (job.checkpoint_seconds > 0) throw Error("--checkpoint does not go with --turntable");
    frames = parse_frame_pattern(job.out);
    if (frames.video) {
      ffmpeg = find_on_path("ffmpeg");
      if (ffmpeg.empty())
        throw Error(printable_path(job.out) +
                    ": --out .mp4 needs ffmpeg on PATH (not found; install ffmpeg), or write the "
                    "frames with --out frames/%04d.png");
      check_writable(job.out);
    } else {
      // The frames' folder (frames/%04d.png into a new frames/) is made once the model and the
      // octree are there, so that a failure before leaves nothing behind; here only its nearest
      // existing ancestor is checked.
      const std::filesystem::path dir = std::filesystem::path(frame_path(frames, 0)).parent_path();
      std::error_code ec;
      if (!dir.empty() && !std::filesystem::exists(dir, ec)) {
        std::filesystem::path up = dir;
        while (!up.empty() && !std::filesystem::exists(up, ec)) up = up.parent_path();
        const std::string have = up.empty() ? "." : up.string();
        // A probe folder made and removed at once: whether a folder can be made there (root's
        // access() would say yes to /proc).
        const std::string where = printable_path(dir.string()) +
                                  ": cannot create the frames' folder in " + printable_path(have);
        if (!std::filesystem::is_directory(have, ec)) throw Error(where + ": not a folder");
        std::string probe = (std::filesystem::path(have) / ".oc-probe-XXXXXX").string();
        if (::mkdtemp(probe.data()) == nullptr) throw Error(where + ": " + std::strerror(errno));
        ::rmdir(probe.c_str());
        frames_dir = dir.string();
      }
    }
  }
  {  // fail on an unwritable or unsupported output before the work; nothing is created yet
    const std::string first = turntable && !frames.video ? frame_path(frames, 0) : job.out;
    if (!frames.video) {
      if (image_format_of(first) == ImageFormat::Unknown)
        throw Error(printable_path(first) + ": unsupported image format (use .png, .pfm or .exr)");
      if (image_format_of(first) == ImageFormat::Exr && !have_openexr())
        throw Error(printable_path(first) + ": this build has no OpenEXR; use .pfm");
      if (part && !is_linear_image(image_format_of(first)))
        throw Error(printable_path(first) +
                    ": --tile and --spp-range write parts for `octocloud merge`, which adds linear "
                    "images: use a .pfm or .exr output");
      if (frames_dir.empty()) check_writable(first);  // else its folder is not there yet
      if (part) check_writable(part_info_path(first));
    }
    if (!job.stats.empty()) check_writable(job.stats);
  }
  // The backend first, so that --backend cuda without a device fails before any work.
  std::string note;
  auto renderer = make_renderer(job.backend, &note);
  const auto t_load = std::chrono::steady_clock::now();
  const Mesh mesh = load_mesh(job.model, read_limits_for_budget(job.max_memory_mb),
                              GridSelection{job.build.grid_name});
  const double load_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count();
  uint64_t file_bytes = 0;
  {
    std::error_code ec;
    file_bytes = uint64_t(std::filesystem::file_size(job.model, ec));
    if (ec) file_bytes = 0;
  }

  // The build holds the mesh and its normalised copy (double precision) while it runs.
  fit_octree_budget(job.build, job.max_memory_mb, mesh_budget_bytes(mesh), frame_bytes(job.frame));
  ProgressBar build_bar("octree");
  job.build.progress = [&](float x) { build_bar.update(x * 100.0, 100.0); };
  // Reported once the octree's estimate is known to fit (an error before stays one line), before
  // the build allocates.
  job.build.on_estimate = [&](const OctreeEstimate& e) {
    std::cerr << (build_bar.enabled() ? "\n" : "");
    if (mesh.grid)
      std::cerr << "volume: grid '" << mesh.grid->name << "', " << mesh.grid->voxels.size()
                << " active voxels of " << mesh.grid->voxel_size << " file units, ";
    else
      std::cerr << "mesh: " << mesh.positions.size() << " vertices, " << mesh.triangles.size()
                << " triangles, ";
    std::cerr << mib_text(double(file_bytes)) << " read in " << load_seconds << " s ("
              << (load_seconds > 0 ? double(file_bytes) / 1e6 / load_seconds : 0.0)
              << " MB/s of file)\n";
    std::cerr << "octree: estimated ~" << e.leaves << " leaves, depth " << e.depth << ", at most "
              << mib_text(double(e.bytes)) << " while building (budget "
              << mib_text(job.build.max_octree_mb * 1048576.0) << ")\n";
  };
  // On the GPU (left in device memory) for the CUDA renderer, else on the CPU.
  // A split render's parts hash the octree's arrays (render_part.h): built in host memory.
  std::string where;
  const Octree tree = build_octree_for(*renderer, mesh, job.build, part, &where);
  build_bar.finish();
  std::cerr << "octree: depth " << tree.header.depth << ", " << tree.header.node_count << " nodes, "
            << tree.header.leaf_count << " leaves, " << octree_node_bytes(tree)
            << " bytes, built in " << tree.build_seconds << " s (octree " << where << ")\n";

  std::cerr << note << "\n";  // after the input is known good: an error stays one line
  // The plan (app/render_plan.h): the estimator, the refusals, the backend's memory.
  const EstimatorChoice choice = choose_light_estimator(job, tree.header.leaf_count);
  job.scene.estimator = choice.estimator;
  const std::string& estimator_reason = choice.reason;
  if (choice.changed) std::cerr << "light: " << choice.reason << "\n";
  PlanFacts facts;
  facts.backend = renderer->backend();
  facts.leaves = tree.header.leaf_count;
  facts.held_bytes = double(mesh_bytes(mesh)) + double(octree_node_bytes(tree)) +
                     double(octree_coverage_bytes(tree)) + double(tree.density_bytes()) +
                     double(frame_bytes(job.frame));
  uint64_t total_bytes = 0;
  facts.device = renderer->device_memory(facts.device_free, total_bytes);
  facts.device_name = renderer->device_name();
  check_light_cache(job, facts);
  {  // the backend's buffers, reported before they are allocated
    const BackendMemory need = backend_memory(tree, job.scene, job.frame);
    std::cerr << (facts.device ? "GPU memory: " : "renderer memory: ")
              << mib_text(double(need.total())) << " (octree " << mib_text(double(need.octree))
              << ", image " << mib_text(double(need.film)) << ", light cache "
              << mib_text(double(need.light_cache)) << ")";
    if (facts.device) std::cerr << " of " << mib_text(double(facts.device_free)) << " free";
    std::cerr << "\n";
    check_backend_memory(need, job, facts);
  }
  renderer->set_octree(tree);  // a GPU build's device arrays: copied within the device
  renderer->set_frame(job.scene, job.camera, job.frame);
  // What a part's pixels depend on, recorded beside it (after the estimator is chosen).
  const nlohmann::json identity = part ? render_identity(job, tree) : nlohmann::json();

  // Passes of a few samples each (samples_per_pass): a progress bar, bounded work per call, and
  // the points where an interrupt or a checkpoint takes the accumulation.
  const double pixels = double(job.frame.width) * job.frame.band_rows();  // the film's
  const uint32_t per_pass =
      samples_per_pass(renderer->backend(), job.frame.width, job.frame.height);
  std::vector<float> rgb;
  double seconds = 0;
  std::string out = job.out;  // the image being rendered (a turntable's current frame)
  int frame_index = 0;
  NoiseEstimate noise;  // the current frame's error from its own noise (app/noise_estimate.h)
  auto write_outputs = [&](bool interrupted, bool checkpoint) {
    // The image, its part description and the stats land together or not at all.
    OutputGroup outputs;
    const uint32_t spp = renderer->samples_done();
    renderer->film().read_mean(rgb);
    const float png_scale = png_scale_for(job.frame.aov, job.exposure, rgb);
    write_image(out, rgb, job.frame.width, job.frame.band_rows(), png_scale);
    if (part) {
      PartInfo info;
      info.width = job.frame.width;
      info.height = job.frame.height;
      info.row_begin = job.frame.row_begin;
      info.rows = job.frame.band_rows();
      info.tile_index = tile.index;
      info.tile_count = tile.count;
      info.spp_begin = range.begin;
      info.spp_end = range.begin + spp;
      info.spp_asked_end = range.end;
      info.dropped_samples = renderer->film().dropped_samples();
      info.exposure = job.exposure;
      info.backend = backend_name(renderer->backend());
      info.device = renderer->device_name();
      info.render = identity;
      write_part_info(part_info_path(out), info);
    }
    const double sps = seconds > 0 ? pixels * spp / seconds : 0.0;
    if (!job.stats.empty()) {
      nlohmann::json s;
      s["backend"] = backend_name(renderer->backend());
      s["device"] = renderer->device_name();
      s["width"] = job.frame.width;
      s["height"] = job.frame.height;
      s["spp"] = spp;
      s["spp_requested"] = spp_todo;
      s["spp_range"] = {range.begin, range.begin + spp};
      s["tile"] = {tile.index, tile.count};
      s["rows"] = {job.frame.row_begin, job.frame.row_begin + job.frame.band_rows()};
      s["interrupted"] = interrupted;
      if (turntable)
        s["turntable"] = {{"frames", f.turntable}, {"frame", frame_index}, {"out", job.out}};
      s["checkpoint"] = checkpoint;
      s["render_seconds"] = seconds;
      s["samples_per_second"] = sps;
      // The error estimated from the image's own noise (app/noise_estimate.h), null before two
      // snapshots.
      s["relmse_estimate"] = noise.relmse() >= 0.0 ? nlohmann::json(noise.relmse()) : nullptr;
      s["relmse_estimate_spp"] = noise.relmse_spp();
      s["dropped_samples"] = renderer->film().dropped_samples();
      s["light_estimator"] = enum_name(kEstimatorNames, job.scene.estimator);
      s["light_estimator_reason"] = estimator_reason;
      s["light_cache_seconds"] = renderer->stats().light_cache_seconds;
      s["max_memory_mb"] = job.max_memory_mb;
      s["model"] = job.model;
      s["mesh"] = {{"vertices", mesh.positions.size()},
                   {"triangles", mesh.triangles.size()},
                   {"file_bytes", file_bytes},
                   {"load_seconds", load_seconds}};
      // Every setting as rendered (the estimator as chosen), in the scene file's keys.
      s["settings"] = job_fields_json(job);
      s["octree"] = {{"resolution", tree.header.resolution},
                     {"fill", fill_name(tree.fill)},
                     {"depth", tree.header.depth},
                     {"nodes", tree.header.node_count},
                     {"leaves", tree.header.leaf_count},
                     {"bytes", octree_node_bytes(tree)},
                     {"coverage_bytes", octree_coverage_bytes(tree)},
                     {"built_on", tree.device ? "gpu" : "cpu"},
                     {"build_seconds", tree.build_seconds},
                     {"root_min", vec_json(tree.header.root_min)},
                     {"root_size", tree.header.root_size}};
      // Invalid UTF-8 (a model path from a scene file) is replaced, not a throw mid-write.
      const std::string text =
          s.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
      write_file_atomic(job.stats, text.data(), text.size());
    }
    outputs.commit();
    return sps;
  };

  // One still, or the turntable's frames: each a full render of job.spp samples from the
  // start camera turned about the target (app/turntable.h); the octree and light cache stay.
  const int frame_count = turntable ? int(f.turntable) : 1;
  std::optional<TemporaryFolder> video_dir;  // a .mp4's frames, removed at the end
  if (turntable && frames.video) video_dir.emplace("octocloud-turntable");
  const FramePattern video_frames = video_frame_pattern(video_dir ? video_dir->path() : "");
  const auto t_all = std::chrono::steady_clock::now();
  bool interrupted = false;
  double sps = 0;
  // The light cache before the first pass, while an interrupt still ends the process at once:
  // a SIGINT during a long cache build (nothing rendered yet) stops it there, not after it.
  renderer->prepare_light_cache();
  if (!frames_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(frames_dir, ec);
    if (ec)
      throw Error(printable_path(frames_dir) +
                  ": cannot create the frames' folder: " + ec.message());
  }
  g_phase = 1;  // from here an interrupt keeps the samples
  for (frame_index = 0; frame_index < frame_count && !interrupted; ++frame_index) {
    if (turntable) {
      out = frames.video ? frame_path(video_frames, frame_index) : frame_path(frames, frame_index);
      renderer->set_frame(job.scene, turntable_frame(job.camera, frame_index, frame_count),
                          job.frame);
    }
    ProgressBar bar(turntable ? "frame " + std::to_string(frame_index + 1) + "/" +
                                    std::to_string(frame_count)
                              : std::string("render"));
    const auto t0 = std::chrono::steady_clock::now();
    auto last_checkpoint = t0;
    noise = NoiseEstimate();
    std::vector<float> noise_rgb;
    double noise_seconds = 0;  // the estimate's image copies, left out of the render time
    auto observe_noise = [&](uint32_t done) {
      const auto n0 = std::chrono::steady_clock::now();
      renderer->film().read_mean(noise_rgb);
      noise.observe(done, noise_rgb);
      noise_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - n0).count();
    };
    while (renderer->samples_done() < spp_todo && g_signals.load() == 0) {
      renderer->render_pass(std::min(per_pass, spp_todo - renderer->samples_done()));
      const uint32_t done = renderer->samples_done();
      if (noise.wants(done)) observe_noise(done);  // a host copy at about 1, 2, 4, ... spp
      const auto now = std::chrono::steady_clock::now();
      if (bar.enabled())
        bar.set_note(progress_note(done, spp_todo, pixels,
                                   std::chrono::duration<double>(now - t0).count() - noise_seconds,
                                   noise));
      bar.update(done, spp_todo);
      if (job.checkpoint_seconds > 0 && renderer->samples_done() < spp_todo &&
          g_signals.load() == 0 &&
          std::chrono::duration<double>(now - last_checkpoint).count() >= job.checkpoint_seconds) {
        seconds = std::chrono::duration<double>(now - t0).count() - noise_seconds;
        write_outputs(false, true);
        std::cerr << (bar.enabled() ? "\n" : "") << "checkpoint: " << renderer->samples_done()
                  << " spp written to " << printable_path(out) << "\n";
        last_checkpoint = std::chrono::steady_clock::now();
      }
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() -
              noise_seconds;
    // The estimate at the final spp too (after the timing).
    if (renderer->samples_done() > noise.relmse_spp() && renderer->samples_done() > 0)
      observe_noise(renderer->samples_done());
    bar.finish();
    // A signal during the last pass interrupts nothing: the render is complete.
    interrupted = g_signals.load() > 0 && renderer->samples_done() < spp_todo;
    sps = write_outputs(interrupted, false);
    if (!frames.video) std::cout << out << "\n";
  }
  --frame_index;  // the last frame written
  if (!turntable) {
    std::cerr << "rendered " << job.frame.width << "x" << job.frame.band_rows();
    if (job.frame.band_rows() != job.frame.height)
      std::cerr << " (rows " << job.frame.row_begin << " to "
                << job.frame.row_begin + job.frame.band_rows() - 1 << " of " << job.frame.height
                << ")";
    std::cerr << " at " << renderer->samples_done() << " spp";
    if (!f.spp_range.empty())
      std::cerr << " (samples " << range.begin << ".." << range.begin + renderer->samples_done() - 1
                << ")";
    std::cerr << (interrupted ? " (interrupted; " + std::to_string(spp_todo) + " asked)"
                              : std::string())
              << " in " << seconds << " s (" << sps / 1e6 << " M samples/s)";
    if (noise.relmse() >= 0.0)
      std::cerr << ", estimated relMSE " << noise.relmse() << " at " << noise.relmse_spp()
                << " spp (from the image's own noise)";
    std::cerr << "\n";
  } else {
    const double all =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
    std::cerr << "rendered " << (frame_index + 1) << " of " << frame_count << " turntable frames, "
              << job.frame.width << "x" << job.frame.height << " at " << job.spp << " spp, in "
              << all << " s\n";
  }
  if (interrupted && frames.video) {  // the frames were temporary: nothing of them is left
    std::cerr << "octocloud: interrupted at frame " << (frame_index + 1) << " of " << frame_count
              << "; no video written"
              << (job.stats.empty() ? "" : "; wrote " + printable_path(job.stats)) << "\n";
    return 130;
  }
  if (interrupted) {
    std::cerr << "octocloud: interrupted at " << renderer->samples_done() << " of " << spp_todo
              << " spp; wrote " << printable_path(out)
              << (job.stats.empty() ? "" : " and " + printable_path(job.stats)) << "\n";
    return 130;
  }
  if (frames.video) {
    encode_video(ffmpeg, video_frames, frame_count, job.out);
    std::cout << job.out << "\n";
  }
  return 0;
}

}  // namespace oc
