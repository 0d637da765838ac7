#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/render_job.h"
#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

namespace {

using nlohmann::json;

Vec3 vec3_of(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw Error(where + " must be an array of 3 numbers");
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) throw Error(where + " must be an array of 3 numbers");
    const double d = j[k].get<double>();
    if (!std::isfinite(d) || std::fabs(d) > double(std::numeric_limits<float>::max()))
      throw Error(where + " must be finite (within the float range)");
    v[k] = float(d);
  }
  return v;
}

// Double, so that "resolution": 0.02 is the same leaf edge as --res 0.02 (a float would be
// 0.0199999996, a slightly different grid).
double number_of(const json& j, const std::string& where) {
  if (!j.is_number()) throw Error(where + " must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw Error(where + " must be finite");
  return v;
}

// A number stored as a float: 1e39 is finite as a double but infinite as a float, so refused.
float float_of(const json& j, const std::string& where) {
  const double v = number_of(j, where);
  if (std::fabs(v) > double(std::numeric_limits<float>::max()))
    throw Error(where + " is out of range (beyond the float range)");
  return float(v);
}

// A whole number in [lo, hi] (counts: spp, bounces, cache samples); never wraps.
uint32_t count_of(const json& j, const std::string& where, double lo, double hi) {
  const double v = number_of(j, where);
  if (v != std::floor(v) || v < lo || v > hi) {
    std::ostringstream m;
    m << where << " must be a whole number in [" << lo << ", " << hi << "]";
    throw Error(m.str());
  }
  return uint32_t(v);
}

std::string string_of(const json& j, const std::string& where) {
  if (!j.is_string()) throw Error(where + " must be a string");
  return j.get<std::string>();
}

bool bool_of(const json& j, const std::string& where) {
  if (!j.is_boolean()) throw Error(where + " must be true or false");
  return j.get<bool>();
}

void check_keys(const json& obj, const std::string& where,
                std::initializer_list<const char*> keys) {
  if (!obj.is_object())
    throw Error((where.empty() ? std::string("the scene") : where.substr(0, where.size() - 1)) +
                " must be a JSON object");
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known) throw Error("unknown key '" + where + it.key() + "'");
  }
}

}  // namespace

// Scene files are small; anything larger is not a scene.
constexpr uint64_t kMaxSceneBytes = uint64_t(16) << 20;

json parse_without_duplicate_keys(const std::string& text, const std::string& path);

void load_scene_file(const std::string& path_in, RenderJob& job) {
  load_scene_text(read_small_file(path_in, kMaxSceneBytes, "scene file"), path_in, job);
}

void load_scene_text(const std::string& text, const std::string& path_in, RenderJob& job) {
  const std::string path = printable_path(path_in);
  json j;
  try {
    j = parse_without_duplicate_keys(text, path);
  } catch (const json::exception& e) {
    throw Error(path + ": not valid JSON: " + e.what());
  }
  try {
    if (!j.is_object()) throw Error("the scene must be a JSON object");
    check_keys(j, "",
               {"model", "resolution", "fill", "camera", "size", "spp", "cloud", "ground", "light",
                "sky", "sphere", "max_bounces", "exposure", "seed", "jitter", "aov", "comment"});
    const std::filesystem::path dir = std::filesystem::path(path_in).parent_path();
    if (j.contains("model")) {
      if (!j["model"].is_string()) throw Error("model must be a file name (a string)");
      std::filesystem::path m = j["model"].get<std::string>();
      job.model = (m.is_relative() ? dir / m : m).lexically_normal().string();
    }
    if (j.contains("resolution")) job.build.resolution = number_of(j["resolution"], "resolution");
    if (j.contains("fill")) {
      if (!j["fill"].is_string()) throw Error("fill must be \"shell\" or \"solid\"");
      job.build.fill = parse_fill(j["fill"].get<std::string>());
    }
    if (j.contains("spp")) job.spp = count_of(j["spp"], "spp", 1, 1e8);
    if (j.contains("exposure")) job.exposure = float_of(j["exposure"], "exposure");
    if (j.contains("seed")) job.frame.seed = count_of(j["seed"], "seed", 0, 4294967295.0);
    if (j.contains("jitter")) job.frame.jitter = bool_of(j["jitter"], "jitter");
    if (j.contains("aov")) job.frame.aov = parse_enum(kAovNames, string_of(j["aov"], "aov"), "aov");
    if (j.contains("max_bounces"))
      job.scene.max_bounces = count_of(j["max_bounces"], "max_bounces", 1, 64);
    if (j.contains("size")) {
      const json& s = j["size"];
      if (!s.is_array() || s.size() != 2) throw Error("size must be [width, height]");
      job.frame.width = int(count_of(s[0], "size[0]", 1, 16384));
      job.frame.height = int(count_of(s[1], "size[1]", 1, 16384));
    }
    if (j.contains("camera")) {
      const json& c = j["camera"];
      check_keys(c, "camera.", {"eye", "target", "up", "fov_y_deg"});
      if (c.contains("eye")) job.camera.eye = vec3_of(c["eye"], "camera.eye");
      if (c.contains("target")) job.camera.target = vec3_of(c["target"], "camera.target");
      if (c.contains("up")) job.camera.up = vec3_of(c["up"], "camera.up");
      if (c.contains("fov_y_deg"))
        job.camera.fov_y_deg = float_of(c["fov_y_deg"], "camera.fov_y_deg");
    }
    if (j.contains("sky")) job.scene.sky = vec3_of(j["sky"], "sky");
    if (j.contains("cloud")) {
      const json& c = j["cloud"];
      check_keys(c, "cloud.",
                 {"alpha", "albedo", "threshold", "estimator", "light_cache_samples", "model",
                  "sigma_t", "g", "density", "max_volume_bounces", "keep_light_cache"});
      if (c.contains("model"))
        job.scene.model =
            parse_enum(kCloudModelNames, string_of(c["model"], "cloud.model"), "cloud.model");
      if (c.contains("sigma_t")) job.scene.sigma_t = float_of(c["sigma_t"], "cloud.sigma_t");
      if (c.contains("g")) job.scene.g = float_of(c["g"], "cloud.g");
      if (c.contains("density"))
        job.scene.density =
            parse_enum(kDensityNames, string_of(c["density"], "cloud.density"), "cloud.density");
      if (c.contains("max_volume_bounces"))
        job.scene.max_volume_bounces =
            count_of(c["max_volume_bounces"], "cloud.max_volume_bounces", 1, kMaxVolumeBounces);
      if (c.contains("alpha")) job.scene.alpha = float_of(c["alpha"], "cloud.alpha");
      if (c.contains("albedo")) job.scene.cloud_albedo = vec3_of(c["albedo"], "cloud.albedo");
      if (c.contains("threshold"))
        job.scene.threshold = float_of(c["threshold"], "cloud.threshold");
      if (c.contains("estimator"))
        job.scene.estimator =
            parse_enum(kEstimatorNames, c["estimator"].get<std::string>(), "cloud.estimator");
      if (c.contains("keep_light_cache"))
        job.light_cache_forced = bool_of(c["keep_light_cache"], "cloud.keep_light_cache");
      if (c.contains("light_cache_samples"))
        job.scene.light_cache_samples =
            count_of(c["light_cache_samples"], "cloud.light_cache_samples", 1, 1048576);
    }
    if (j.contains("ground")) {
      const json& g = j["ground"];
      if (g.is_null()) {
        job.scene.ground = false;
      } else {
        check_keys(g, "ground.", {"enabled", "y", "albedo"});
        job.scene.ground = !g.contains("enabled") || bool_of(g["enabled"], "ground.enabled");
        if (g.contains("y")) job.scene.ground_y = float_of(g["y"], "ground.y");
        if (g.contains("albedo")) job.scene.ground_albedo = vec3_of(g["albedo"], "ground.albedo");
      }
    }
    if (j.contains("light")) {
      const json& l = j["light"];
      check_keys(l, "light.", {"position", "intensity", "radius"});
      if (l.contains("position"))
        job.scene.light_position = vec3_of(l["position"], "light.position");
      if (l.contains("intensity"))
        job.scene.light_intensity = vec3_of(l["intensity"], "light.intensity");
      if (l.contains("radius")) job.scene.light_radius = float_of(l["radius"], "light.radius");
    }
    if (j.contains("sphere")) {
      const json& s = j["sphere"];
      if (s.is_null()) {
        job.scene.sphere = false;
      } else {
        check_keys(s, "sphere.", {"enabled", "center", "radius", "material", "ior", "tint"});
        job.scene.sphere = !s.contains("enabled") || bool_of(s["enabled"], "sphere.enabled");
        if (s.contains("center")) job.scene.sphere_center = vec3_of(s["center"], "sphere.center");
        if (s.contains("radius")) job.scene.sphere_radius = float_of(s["radius"], "sphere.radius");
        if (s.contains("ior")) job.scene.sphere_ior = float_of(s["ior"], "sphere.ior");
        if (s.contains("tint")) job.scene.sphere_tint = vec3_of(s["tint"], "sphere.tint");
        if (s.contains("material"))
          job.scene.sphere_material =
              parse_enum(kSphereMaterialNames, s["material"].get<std::string>(), "sphere.material");
      }
    }
    job.build.coverage = needs_coverage(job.scene);
  } catch (const json::exception& e) {
    throw Error(path + ": " + e.what());
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

double parse_decimal(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0')
    throw Error(flag + " expects a number, got '" + text + "'");
  return v;
}

std::string decimal_text(double v) {
  char s[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(s, sizeof s, "%.*g", p, v);
    if (std::strtod(s, nullptr) == v) break;
  }
  return s;
}

double round_to_digits(double v, int digits) {
  char s[40];
  std::snprintf(s, sizeof s, "%.*g", std::clamp(digits, 1, 17), v);
  return std::strtod(s, nullptr);
}

Vec3 parse_vec3(const std::string& flag, const std::string& text) {
  Vec3 v;
  std::stringstream s(text);
  std::string part;
  int k = 0;
  while (std::getline(s, part, ',')) {
    if (k >= 3) break;
    char* end = nullptr;
    const float f = std::strtof(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0' || !std::isfinite(f)) {
      k = -1;
      break;
    }
    v[k++] = f;
  }
  if (k != 3 || std::count(text.begin(), text.end(), ',') != 2)
    throw Error(flag + " expects three finite numbers x,y,z, got '" + text + "'");
  return v;
}

void parse_size(const std::string& text, int& width, int& height) {
  const size_t x = text.find('x');
  auto bad = [&]() {
    return Error("--size expects WxH with 1 <= W, H <= 16384, got '" + text + "'");
  };
  if (x == std::string::npos) throw bad();
  const std::string a = text.substr(0, x), b = text.substr(x + 1);
  if (a.empty() || b.empty() || a.find_first_not_of("0123456789") != std::string::npos ||
      b.find_first_not_of("0123456789") != std::string::npos || a.size() > 6 || b.size() > 6)
    throw bad();
  width = std::stoi(a);
  height = std::stoi(b);
  if (width < 1 || height < 1 || width > 16384 || height > 16384) throw bad();
}

// A scene file whose object names a key twice is refused naming it (JSON parsers keep the last
// silently, so one of the two values would be lost without a word).
json parse_without_duplicate_keys(const std::string& text, const std::string& path) {
  std::vector<std::vector<std::string>> keys;  // the keys seen, per open object
  std::vector<std::string> where;              // the key path, for the message
  std::string last_key, duplicate;
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        keys.emplace_back();
        where.push_back(last_key);
        break;
      case json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        if (!where.empty()) where.pop_back();
        break;
      case json::parse_event_t::key: {
        last_key = parsed.get<std::string>();
        if (!keys.empty()) {
          auto& seen = keys.back();
          if (duplicate.empty() && std::find(seen.begin(), seen.end(), last_key) != seen.end()) {
            std::string full;
            for (size_t i = 1; i < where.size(); ++i) full += where[i] + ".";
            duplicate = full + last_key;
          }
          seen.push_back(last_key);
        }
        break;
      }
      case json::parse_event_t::array_start:
        last_key.clear();
        break;
      default:
        break;
    }
    return true;
  };
  json j = json::parse(text, check);
  if (!duplicate.empty())
    throw Error(path + ": key '" + duplicate + "' is given twice (which one was meant?)");
  return j;
}

void validate_job(const RenderJob& job) {
  const Camera& c = job.camera;
  const Vec3d f = Vec3d(c.target) - Vec3d(c.eye);
  if (!(length(f) > 0.0)) throw Error("camera: eye and target are the same point");
  if (!(length(Vec3d(c.up)) > 0.0)) throw Error("camera: up is zero");
  const Vec3d r = cross(normalize(f), normalize(Vec3d(c.up)));
  if (!(length(r) > 1e-6)) throw Error("camera: up is parallel to the view direction");
  if (!(c.fov_y_deg > 0.0f && c.fov_y_deg < 180.0f))
    throw Error("camera: fov must be in (0, 180) degrees");
  if (job.frame.width < 1 || job.frame.height < 1 || job.frame.width > 16384 ||
      job.frame.height > 16384)
    throw Error("image size must be between 1x1 and 16384x16384");
  const Scene& s = job.scene;
  if (!(s.alpha >= 0.0f && s.alpha <= 1.0f)) throw Error("alpha must be in [0, 1]");
  if (!(s.threshold >= 0.0f && s.threshold < 1.0f)) throw Error("threshold must be in [0, 1)");
  if (!(s.light_radius >= 0.0f)) throw Error("light radius must be >= 0");
  // Physically meaningless values: light adds energy, surfaces reflect at most what arrives.
  const auto channels_in = [](const Vec3& v, float lo, float hi) {
    for (int k = 0; k < 3; ++k)
      if (!(v[k] >= lo && v[k] <= hi)) return false;
    return true;
  };
  if (!channels_in(s.light_intensity, 0.0f, 3.0e38f))
    throw Error("light.intensity must be finite and >= 0 per channel");
  if (!channels_in(s.sky, 0.0f, 3.0e38f)) throw Error("sky must be finite and >= 0 per channel");
  if (!channels_in(s.ground_albedo, 0.0f, 1.0f))
    throw Error("ground.albedo must be in [0, 1] per channel");
  if (!channels_in(s.cloud_albedo, 0.0f, 1.0f))
    throw Error("cloud.albedo must be in [0, 1] per channel");
  if (s.sphere && !channels_in(s.sphere_tint, 0.0f, 1.0f))
    throw Error("sphere.tint must be in [0, 1] per channel");
  if (s.sphere && !(s.sphere_radius > 0.0f)) throw Error("sphere radius must be > 0");
  if (s.sphere && !(s.sphere_ior >= 1.0f)) throw Error("sphere ior must be >= 1");
  if (s.max_bounces < 1 || s.max_bounces > 64) throw Error("max_bounces must be in [1, 64]");
  if (!(s.sigma_t >= 0.0f && s.sigma_t <= kMaxSigmaT))
    throw Error("sigma_t must be in [0, 1e8] per world unit");
  if (!(s.g > -1.0f && s.g < 1.0f)) throw Error("g must be in (-1, 1)");
  for (int k = 0; k < 3; ++k)
    if (!(s.cloud_albedo[k] >= 0.0f && s.cloud_albedo[k] <= 1.0f) &&
        s.model == CloudModel::Physical)
      throw Error("the physical medium's albedo must be in [0, 1] per channel");
  if (s.max_volume_bounces < 1 || s.max_volume_bounces > kMaxVolumeBounces)
    throw Error("max_volume_bounces must be in [1, " + std::to_string(kMaxVolumeBounces) + "]");
  if (s.light_cache_samples < 1 || s.light_cache_samples > 1048576)
    throw Error("light_cache_samples must be in [1, 1048576]");
  if (job.spp < 1) throw Error("spp must be at least 1");
  if (!(job.exposure > 0.0f) || !std::isfinite(job.exposure))
    throw Error("exposure must be a finite number > 0");
}

}  // namespace oc
