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
#include "app/settings_json.h"
#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

using nlohmann::json;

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
    // Every key but the model (a path) and comments is a row of a field table (app/job_fields.h).
    check_known_keys(j, {"model", "grid", "comment"});
    const std::filesystem::path dir = std::filesystem::path(path_in).parent_path();
    if (j.contains("model")) {
      if (!j["model"].is_string()) throw Error("model must be a file name (a string)");
      std::filesystem::path m = j["model"].get<std::string>();
      job.model = (m.is_relative() ? dir / m : m).lexically_normal().string();
    }
    if (j.contains("grid")) {
      if (!j["grid"].is_string()) throw Error("grid must be a grid name (a string)");
      job.build.grid_name = j["grid"].get<std::string>();
    }
    read_job_fields(j, job);
    // A volume model with no resolution in its scene is built at the grid's own voxel size.
    job.build.resolution_from_grid = !j.contains("resolution");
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
  // Every field in its range (the rows of app/job_fields.h and render/scene_fields.h), then
  // what no single row can say.
  check_job_fields(job);
  const Camera& c = job.camera;
  const Vec3d f = Vec3d(c.target) - Vec3d(c.eye);
  if (!(length(f) > 0.0)) throw Error("camera: eye and target are the same point");
  if (!(length(Vec3d(c.up)) > 0.0)) throw Error("camera: up is zero");
  const Vec3d r = cross(normalize(f), normalize(Vec3d(c.up)));
  if (!(length(r) > 1e-6)) throw Error("camera: up is parallel to the view direction");
}

}  // namespace oc
