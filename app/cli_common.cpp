#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/cli.h"
#include "app/default_scene.h"
#include "app/render_plan.h"
#include "app/settings_json.h"
#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

std::string executable_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string asset_dir() {
  if (const char* env = std::getenv("OCTOCLOUD_ASSETS")) return env;
  const std::string exe = executable_dir();
  if (exe.empty()) return "";
  namespace fs = std::filesystem;
  // Installed (bin/ -> share/octocloud/assets), then a build folder inside the checkout.
  for (const fs::path& p :
       {fs::path(exe) / OC_INSTALLED_ASSETS_REL, fs::path(exe) / ".." / "assets"}) {
    std::error_code ec;
    if (fs::is_regular_file(p / "bunny.obj", ec)) return p.lexically_normal().string();
  }
  return "";
}

std::string default_bunny_scene() {
  const std::string dir = asset_dir();
  return (std::filesystem::path(dir.empty() ? "assets" : dir) / "scenes" / "bunny.json").string();
}

void apply_default_scene(RenderJob& job) {
  // The values are built in; only the bunny model itself is looked for (beside the binary).
  load_scene_text(kDefaultSceneJson, default_bunny_scene(), job);
  if (asset_dir().empty()) job.model.clear();
}

void add_render_flags(CLI::App& cmd, RenderFlags& f) {
  // The settings' help from their rows (app/job_fields.h, render/scene_fields.h), with the
  // default scene's values.
  // Parsed once, though render and view both add these flags.
  static const RenderJob d = [] {
    RenderJob job;
    apply_default_scene(job);
    return job;
  }();
  const auto scene = [&](const char* key) { return flag_help(kSceneFields, d.scene, key); };
  const auto camera = [&](const char* key) { return flag_help(kCameraFields, d.camera, key); };
  const auto frame = [&](const char* key) { return flag_help(kFrameFields, d.frame, key); };
  const auto build = [&](const char* key) { return flag_help(kBuildFields, d.build, key); };
  const auto job = [&](const char* key) { return flag_help(kJobFields, d, key); };
  cmd.add_option("--scene", f.scene, "scene file (JSON); default: the bundled bunny scene");
  cmd.add_option("--model", f.model,
                 "model file: a mesh (.obj, .ply, .ply.gz) or a volume (.vdb, .nvdb, a float "
                 "grid); overrides the scene's");
  cmd.add_option("--grid", f.grid,
                 "volume models: the grid to render (default 'density', else the only float grid)");
  f.o_cutoff = cmd.add_option("--density-cutoff", f.density_cutoff, build("density_cutoff"));
  cmd.add_flag("--keep-units", f.keep_units, build("keep_units"));
  cmd.add_option("--interpolation", f.interpolation, build("interpolation"));
  f.o_res = cmd.add_option("--res", f.res, build("resolution"));
  cmd.add_option("--fill", f.fill, build("fill"));
  f.o_mb = cmd.add_option("--max-octree-mb", f.max_octree_mb, build("max_octree_mb"));
  f.o_mm = cmd.add_option(
      "--max-memory-mb", f.max_memory_mb,
      "total memory budget: mesh, octree, light cache, images (MiB; default half the machine's)");
  f.o_checkpoint =
      cmd.add_option("--checkpoint", f.checkpoint,
                     "write the image accumulated so far this often (seconds; default never)");
  f.o_alpha = cmd.add_option("--alpha", f.alpha, scene("cloud.alpha"));
  f.o_threshold = cmd.add_option("--threshold", f.threshold, scene("cloud.threshold"));
  f.o_spp = cmd.add_option("--spp", f.spp, job("spp"));
  cmd.add_option("--size", f.size,
                 "image size WxH (pixels; in [1, 16384] each; default " +
                     std::to_string(d.frame.width) + "x" + std::to_string(d.frame.height) + ")");
  cmd.add_option("--eye", f.eye, camera("camera.eye"));
  cmd.add_option("--target", f.target, camera("camera.target"));
  cmd.add_option("--up", f.up, camera("camera.up"));
  f.o_fov = cmd.add_option("--fov", f.fov, camera("camera.fov_y_deg"));
  cmd.add_flag("--no-jitter", f.no_jitter, "rays through pixel centres (default: jittered)");
  f.o_seed = cmd.add_option("--seed", f.seed, frame("seed"));
  cmd.add_option("--backend", f.backend,
                 "which renderer: the CPU, the GPU, or the GPU when usable (cpu | cuda | auto; "
                 "default auto)");
  cmd.add_option(
      "--light-cache", f.light_cache,
      "the per-leaf light cache, or shadow rays per voxel; on also keeps the cache where "
      "shadow rays would cost less (on | off; default the scene's estimator)");
  f.o_lcs = cmd.add_option("--light-cache-samples", f.light_cache_samples,
                           scene("cloud.light_cache_samples"));
  cmd.add_option("--aov", f.aov, frame("aov"));
  cmd.add_option("--medium", f.medium, scene("cloud.model"));
  f.o_sigma_t = cmd.add_option("--sigma-t", f.sigma_t, scene("cloud.sigma_t"));
  cmd.add_option("--albedo", f.albedo, scene("cloud.albedo"));
  f.o_g = cmd.add_option("--g", f.g, scene("cloud.g"));
  f.o_mvb = cmd.add_option("--max-volume-bounces", f.max_volume_bounces,
                           scene("cloud.max_volume_bounces"));
  cmd.add_option("--density", f.density, scene("cloud.density"));
  cmd.add_option("--emission", f.emission, scene("cloud.emission"));
  f.o_exposure = cmd.add_option("--exposure", f.exposure, job("exposure"));
  cmd.add_option("--stats", f.stats, "write the run's figures and settings as JSON");
}

double memory_budget_flag(double value, const CLI::Option* given) {
  if (!given || !given->count()) return default_max_memory_mb();
  if (!(value > 0.0) || !std::isfinite(value))
    throw Error("--max-memory-mb must be a positive number");
  return value;
}

void fit_octree_budget(BuildOptions& options, double max_memory_mb, uint64_t used_bytes,
                       uint64_t frame_bytes) {
  const double left_mb = octree_share_mb(kUnbounded, max_memory_mb, used_bytes, frame_bytes);
  std::ostringstream note;
  note << "--max-memory-mb " << max_memory_mb << " less " << mib_text(double(used_bytes))
       << " for the mesh";
  if (frame_bytes) note << " and " << mib_text(double(frame_bytes)) << " for the image buffers";
  if (!(left_mb > 0.0))
    throw Error("the memory budget is spent before the octree (" + note.str() + ")");
  if (left_mb < options.max_octree_mb) {
    options.max_octree_mb = left_mb;
    options.budget_note = note.str();
  }
}

namespace {

// A whole-number flag, as CLI11 read it (64-bit), within its field row's range before it is
// narrowed; the message quotes the flag as typed.
template <class S, size_t N>
uint32_t count_flag(const Field<S> (&table)[N], const char* key, const char* flag, long long v,
                    const CLI::Option* given) {
  const Field<S>& row = field_row(table, key);
  if (double(v) < row.lo || double(v) > row.hi)
    throw Error(std::string(flag) + " must be between " + std::to_string((long long)row.lo) +
                " and " + std::to_string((long long)row.hi) + ", got " +
                (given->results().empty() ? std::to_string(v) : given->results().back()));
  return uint32_t(v);
}

}  // namespace

RenderJob make_job(const RenderFlags& f, const std::string& default_scene) {
  RenderJob job;
  if (!f.scene.empty())
    load_scene_file(f.scene, job);
  else if (default_scene.empty())
    apply_default_scene(job);
  else
    load_scene_file(default_scene, job);
  if (!f.model.empty()) {
    job.model = f.model;
    // The default scene's resolution is the bunny's: a volume given by --model alone is built
    // at its own voxel size.
    if (f.scene.empty()) job.build.resolution_from_grid = true;
  }
  if (f.o_res && f.o_res->count()) {
    job.build.resolution = parse_decimal("--res", f.res);
    job.build.resolution_from_grid = false;
  }
  if (!f.grid.empty()) job.build.grid_name = f.grid;
  if (f.o_cutoff && f.o_cutoff->count()) {
    if (!std::isfinite(f.density_cutoff)) throw Error("--density-cutoff must be a finite number");
    job.build.density_cutoff = f.density_cutoff;
  }
  if (f.keep_units) job.build.keep_units = true;
  if (!f.interpolation.empty())
    job.build.interpolation = parse_enum(kInterpolationNames, f.interpolation, "--interpolation");
  if (!f.fill.empty()) job.build.fill = parse_fill(f.fill);
  if (f.o_mb && f.o_mb->count()) {
    if (!(f.max_octree_mb > 0.0) || !std::isfinite(f.max_octree_mb))
      throw Error("--max-octree-mb must be a positive number");
    job.build.max_octree_mb = f.max_octree_mb;
  }
  job.max_memory_mb = memory_budget_flag(f.max_memory_mb, f.o_mm);
  if (f.o_checkpoint && f.o_checkpoint->count()) {
    if (!(f.checkpoint > 0.0) || !std::isfinite(f.checkpoint))
      throw Error("--checkpoint must be a positive number of seconds");
    job.checkpoint_seconds = f.checkpoint;
  }
  if (f.o_alpha && f.o_alpha->count()) job.scene.alpha = float(f.alpha);
  if (f.o_threshold && f.o_threshold->count()) job.scene.threshold = float(f.threshold);
  if (f.o_spp && f.o_spp->count()) job.spp = count_flag(kJobFields, "spp", "--spp", f.spp, f.o_spp);
  if (!f.size.empty()) parse_size(f.size, job.frame.width, job.frame.height);
  if (!f.eye.empty()) job.camera.eye = parse_vec3("--eye", f.eye);
  if (!f.target.empty()) job.camera.target = parse_vec3("--target", f.target);
  if (!f.up.empty()) job.camera.up = parse_vec3("--up", f.up);
  if (f.o_fov && f.o_fov->count()) job.camera.fov_y_deg = float(f.fov);
  if (f.no_jitter) job.frame.jitter = false;
  if (f.o_seed && f.o_seed->count())
    job.frame.seed = count_flag(kFrameFields, "seed", "--seed", f.seed, f.o_seed);
  if (!f.backend.empty()) job.backend = parse_backend(f.backend);
  if (!f.light_cache.empty()) {
    if (f.light_cache == "on")
      job.scene.estimator = LightEstimator::LightCache, job.light_cache_forced = true;
    else if (f.light_cache == "off")
      job.scene.estimator = LightEstimator::ShadowRays;
    else
      throw Error("--light-cache expects on or off, got '" + f.light_cache + "'");
  }
  if (f.o_lcs && f.o_lcs->count())
    job.scene.light_cache_samples =
        count_flag(kSceneFields, "cloud.light_cache_samples", "--light-cache-samples",
                   f.light_cache_samples, f.o_lcs);
  if (!f.aov.empty()) job.frame.aov = parse_enum(kAovNames, f.aov, "--aov");
  if (!f.medium.empty()) job.scene.model = parse_enum(kCloudModelNames, f.medium, "--medium");
  if (f.o_sigma_t && f.o_sigma_t->count()) job.scene.sigma_t = float(f.sigma_t);
  if (!f.albedo.empty()) job.scene.cloud_albedo = parse_vec3("--albedo", f.albedo);
  if (f.o_g && f.o_g->count()) job.scene.g = float(f.g);
  if (f.o_mvb && f.o_mvb->count())
    job.scene.max_volume_bounces =
        count_flag(kSceneFields, "cloud.max_volume_bounces", "--max-volume-bounces",
                   f.max_volume_bounces, f.o_mvb);
  if (!f.density.empty()) job.scene.density = parse_enum(kDensityNames, f.density, "--density");
  if (!f.emission.empty()) job.scene.emission = parse_vec3("--emission", f.emission);
  if (f.o_exposure && f.o_exposure->count()) job.exposure = float(f.exposure);
  if (std::isnan(job.build.resolution)) throw Error("--res must be a positive number, got nan");
  job.out = f.out;
  job.stats = f.stats;
  if (job.model.empty()) {
    if (f.scene.empty() && asset_dir().empty())
      throw Error(
          "no model: the bundled bunny was not found beside the executable (" + executable_dir() +
          "/" OC_INSTALLED_ASSETS_REL " or ../assets; or set OCTOCLOUD_ASSETS); give --model FILE");
    throw Error("no model: give --model FILE or a --scene with a model");
  }
  job.build.coverage = needs_coverage(job.scene);
  validate_job(job);
  depth_for_resolution(job.build.resolution);  // a bad resolution fails here, before loading
  return job;
}

}  // namespace oc
