#include "app/viewer_core/scene_snapshot.h"

#include <cstdlib>
#include <filesystem>

#include "app/atomic_file.h"
#include "app/cli.h"
#include "app/viewer_core/screenshot.h"

namespace oc {

RenderJob shown_job(const ShownView& v) {
  RenderJob job;
  job.model = v.model;
  job.build.resolution = v.resolution;
  job.build.fill = v.fill;
  apply_volume_choices(v.volume, job.build);
  job.scene = v.scene;
  job.build.coverage = needs_coverage(v.scene);
  job.camera = v.camera;
  job.frame = v.frame;
  job.spp = v.spp;
  job.exposure = v.exposure;
  job.light_cache_forced = v.scene.estimator == LightEstimator::LightCache;
  return job;
}

std::string save_scene_file(const std::string& dir, const RenderJob& job, std::time_t when) {
  const std::string path =
      unique_screenshot_path(dir, screenshot_file_name(when, job.spp, ".json"));
  const std::string text = scene_json(job);
  write_file_atomic(path, text.data(), text.size());
  return path;
}

std::string recovery_scene_path() {
  namespace fs = std::filesystem;
  const char* state = std::getenv("XDG_STATE_HOME");
  if (state && state[0] == '/')
    return (fs::path(state) / "octocloud" / "recovery-scene.json").string();
  const char* home = std::getenv("HOME");
  if (home && home[0] == '/')
    return (fs::path(home) / ".local" / "state" / "octocloud" / "recovery-scene.json").string();
  return "";
}

std::string reproduce_command(const std::string& scene_path, const RenderJob& job,
                              const std::string& out) {
  const std::string dir = executable_dir();
  const std::string exe = dir.empty() ? std::string("octocloud") : dir + "/octocloud";
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(scene_path, ec);
  return render_command(exe, ec ? scene_path : abs.lexically_normal().string(), job.spp, out);
}

}  // namespace oc
