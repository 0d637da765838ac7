// The scene file writer beside the reader (app/scene_io.cpp): what the viewer hands to a batch
// render. Every unit is the reader's: world units (normalised model frame), degrees for the fov.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/render_job.h"
#include "base/field_count.h"

namespace oc {

// A field added to one of these and not written here fails to compile: update scene_json, the
// reader and the round-trip test (tests/unit/test_scene_write.cpp), then these counts.
static_assert(field_count<Scene>() == 24, "Scene changed: update scene_json and its reader");
static_assert(field_count<Camera>() == 4, "Camera changed: update scene_json and its reader");
// FrameSettings' band of rows and first sample (row_begin, rows, first_sample) are not written:
// they choose a part of a split render (--tile, --spp-range), and a scene is the whole render.
static_assert(field_count<FrameSettings>() == 8, "FrameSettings changed: update scene_json");

namespace {

using nlohmann::json;

// The shortest decimal that reads back (strtof, and float(strtod) as the reader does) to f; the
// exact double of f where no shorter one does.
json num(float f) {
  char s[32];
  for (int p = 1; p <= 9; ++p) {
    std::snprintf(s, sizeof s, "%.*g", p, double(f));
    const double d = std::strtod(s, nullptr);
    if (float(d) == f) return d;
  }
  return double(f);
}

json vec(const Vec3& v) {
  return json::array({num(v.x), num(v.y), num(v.z)});
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string scene_json(const RenderJob& job) {
  const Scene& s = job.scene;
  json j;
  if (!job.model.empty())
    j["model"] = std::filesystem::absolute(job.model).lexically_normal().string();
  j["resolution"] = job.build.resolution;  // a double: nlohmann writes the shortest exact text
  j["fill"] = fill_name(job.build.fill);
  j["size"] = json::array({job.frame.width, job.frame.height});
  j["spp"] = job.spp;
  j["seed"] = job.frame.seed;
  j["jitter"] = job.frame.jitter;
  j["aov"] = enum_name(kAovNames, job.frame.aov);
  j["exposure"] = num(job.exposure);
  j["max_bounces"] = s.max_bounces;
  j["camera"] = {{"eye", vec(job.camera.eye)},
                 {"target", vec(job.camera.target)},
                 {"up", vec(job.camera.up)},
                 {"fov_y_deg", num(job.camera.fov_y_deg)}};
  j["cloud"] = {{"model", enum_name(kCloudModelNames, s.model)},
                {"alpha", num(s.alpha)},
                {"albedo", vec(s.cloud_albedo)},
                {"threshold", num(s.threshold)},
                {"estimator", enum_name(kEstimatorNames, s.estimator)},
                {"keep_light_cache", job.light_cache_forced},
                {"light_cache_samples", s.light_cache_samples},
                {"sigma_t", num(s.sigma_t)},
                {"g", num(s.g)},
                {"density", enum_name(kDensityNames, s.density)},
                {"max_volume_bounces", s.max_volume_bounces}};
  j["light"] = {{"position", vec(s.light_position)},
                {"intensity", vec(s.light_intensity)},
                {"radius", num(s.light_radius)}};
  j["sky"] = vec(s.sky);
  // Objects with "enabled", so that an off ground or sphere keeps its values too.
  j["ground"] = {{"enabled", s.ground}, {"y", num(s.ground_y)}, {"albedo", vec(s.ground_albedo)}};
  j["sphere"] = {{"enabled", s.sphere},
                 {"center", vec(s.sphere_center)},
                 {"radius", num(s.sphere_radius)},
                 {"material", enum_name(kSphereMaterialNames, s.sphere_material)},
                 {"ior", num(s.sphere_ior)},
                 {"tint", vec(s.sphere_tint)}};
  return j.dump(2) + "\n";
}

std::string render_command(const std::string& exe, const std::string& scene_path, uint32_t spp,
                           const std::string& out) {
  return quoted(exe) + " render --scene " + quoted(scene_path) + " --spp " + std::to_string(spp) +
         " --out " + quoted(out);
}

}  // namespace oc
