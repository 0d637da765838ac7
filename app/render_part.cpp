#include "app/render_part.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "app/atomic_file.h"
#include "app/settings_json.h"
#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

namespace {

constexpr uint64_t kMaxPartInfoBytes = uint64_t(16) << 20;  // a description is a few KiB
constexpr int64_t kMaxImageSide = 65536;                    // as the image readers allow

using nlohmann::json;

template <class T>
void hash_bytes(uint64_t& h, const std::vector<T>& v) {
  const unsigned char* p = reinterpret_cast<const unsigned char*>(v.data());
  const size_t n = v.size() * sizeof(T);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  // The length too, so that moving bytes between the arrays changes the hash.
  for (int k = 0; k < 8; ++k) {
    h ^= (uint64_t(n) >> (8 * k)) & 0xffu;
    h *= 0x100000001b3ull;
  }
}

template <class T>
T field(const json& j, const char* key, const std::string& path) {
  if (!j.contains(key))
    throw Error(printable_path(path) + ": not an octocloud part description (no '" + key + "')");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw Error(printable_path(path) + ": '" + key + "' has the wrong type");
  }
}

// An integer JSON value in [lo, hi] (a float, a string or one out of range is refused by name).
int64_t integer_value(const json& v, const char* key, const std::string& path, int64_t lo,
                      int64_t hi) {
  int64_t x = 0;
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u > uint64_t(INT64_MAX))
      x = INT64_MAX;
    else
      x = int64_t(u);
  } else if (v.is_number_integer()) {
    x = v.get<int64_t>();
  } else {
    throw Error(printable_path(path) + ": '" + key + "' must be an integer");
  }
  if (x < lo || x > hi)
    throw Error(printable_path(path) + ": '" + key + "' is " + std::to_string(x) + ", outside " +
                std::to_string(lo) + ".." + std::to_string(hi));
  return x;
}

int64_t integer_field(const json& j, const char* key, const std::string& path, int64_t lo,
                      int64_t hi) {
  if (!j.contains(key))
    throw Error(printable_path(path) + ": not an octocloud part description (no '" + key + "')");
  return integer_value(j.at(key), key, path, lo, hi);
}

}  // namespace

TileSpec parse_tile(const std::string& text) {
  TileSpec t;
  char slash = 0, extra = 0;
  long long i = -1, n = -1;
  std::istringstream in(text);
  if (!(in >> i >> slash >> n) || slash != '/' || (in >> extra) || n < 1 || n > 1000000 || i < 0 ||
      i >= n)
    throw Error("--tile expects I/N with 0 <= I < N <= 1000000 (tile I of N bands of rows), got '" +
                text + "'");
  t.index = int(i);
  t.count = int(n);
  return t;
}

void tile_rows(const TileSpec& tile, int height, int& row_begin, int& rows) {
  if (tile.count > height)
    throw Error("--tile " + std::to_string(tile.index) + "/" + std::to_string(tile.count) +
                ": more tiles than the image's " + std::to_string(height) + " rows");
  const int64_t h = height;
  row_begin = int(h * tile.index / tile.count);
  rows = int(h * (tile.index + 1) / tile.count) - row_begin;
}

SampleRange parse_spp_range(const std::string& text) {
  char colon = 0, extra = 0;
  long long a = -1, b = -1;
  std::istringstream in(text);
  if (!(in >> a >> colon >> b) || colon != ':' || (in >> extra) || a < 0 || b <= a || b > 100000000)
    throw Error(
        "--spp-range expects A:B with 0 <= A < B <= 100000000 (samples A to B-1 of the sequence), "
        "got '" +
        text + "'");
  return SampleRange{uint32_t(a), uint32_t(b)};
}

std::string part_info_path(const std::string& image_path) {
  return image_path + ".json";
}

std::string octree_content_hash(const Octree& tree) {
  uint64_t h = 0xcbf29ce484222325ull;
  hash_bytes(h, tree.nodes);
  hash_bytes(h, tree.leaf_codes);
  hash_bytes(h, tree.coverage);
  hash_bytes(h, tree.density);
  if (!tree.density_corners.empty()) hash_bytes(h, tree.density_corners);  // linear volumes
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

json render_identity(const RenderJob& job, const Octree& tree) {
  // The scene, camera and frame in the scene file's keys (the field tables), less the job's
  // own rows (spp and exposure are the part's, recorded beside it) and the build's (below, as
  // built).
  json scene = json::object();
  write_fields(kSceneFields, job.scene, scene);
  write_fields(kCameraFields, job.camera, scene);
  write_fields(kFrameFields, job.frame, scene);
  return {{"scene", scene},
          {"octree",
           {{"resolution", tree.header.resolution},
            {"fill", fill_name(tree.fill)},
            {"leaves", tree.header.leaf_count},
            {"content_hash", octree_content_hash(tree)}}}};
}

void write_part_info(const std::string& path, const PartInfo& p) {
  const json j = {{"octocloud_part", 1},
                  {"width", p.width},
                  {"height", p.height},
                  {"row_begin", p.row_begin},
                  {"rows", p.rows},
                  {"tile", {p.tile_index, p.tile_count}},
                  {"spp_range", {p.spp_begin, p.spp_end}},
                  {"spp", p.spp_end - p.spp_begin},
                  {"spp_asked_end", p.spp_asked_end},
                  {"dropped_samples", p.dropped_samples},
                  {"exposure", p.exposure},
                  {"backend", p.backend},
                  {"device", p.device},
                  {"render", p.render}};
  const std::string text = j.dump(2, ' ', false, json::error_handler_t::replace) + "\n";
  write_file_atomic(path, text.data(), text.size());
}

PartInfo read_part_info(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0 && errno == ENOENT)
    throw Error(printable_path(path) +
                ": cannot open the part description (a part is rendered with --tile or "
                "--spp-range, which write IMAGE.json beside the image)");
  // The input layer: a regular file only (a FIFO would block, /dev/zero never end), its size
  // checked before it is read.
  const std::string text = read_small_file(path, kMaxPartInfoBytes, "part description");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception&) {
    throw Error(printable_path(path) + ": not JSON");
  }
  if (!j.is_object() || !j.contains("octocloud_part"))
    throw Error(printable_path(path) + ": not an octocloud part description");
  PartInfo p;
  // Every count as a 64-bit integer within its range before any sum of two is formed.
  p.width = int(integer_field(j, "width", path, 1, kMaxImageSide));
  p.height = int(integer_field(j, "height", path, 1, kMaxImageSide));
  p.row_begin = int(integer_field(j, "row_begin", path, 0, kMaxImageSide - 1));
  p.rows = int(integer_field(j, "rows", path, 1, kMaxImageSide));
  const json& tile = j.contains("tile") ? j["tile"] : json();
  const json& range = j.contains("spp_range") ? j["spp_range"] : json();
  if (!tile.is_array() || !range.is_array() || tile.size() != 2 || range.size() != 2)
    throw Error(printable_path(path) + ": 'tile' and 'spp_range' must be pairs");
  p.tile_index = int(integer_value(tile[0], "tile", path, -1, kMaxImageSide));
  p.tile_count = int(integer_value(tile[1], "tile", path, 0, kMaxImageSide));
  p.spp_begin = uint32_t(integer_value(range[0], "spp_range", path, 0, UINT32_MAX));
  p.spp_end = uint32_t(integer_value(range[1], "spp_range", path, 0, UINT32_MAX));
  p.spp_asked_end = uint32_t(integer_field(j, "spp_asked_end", path, 0, UINT32_MAX));
  p.dropped_samples = field<double>(j, "dropped_samples", path);
  p.exposure = field<float>(j, "exposure", path);
  p.backend = field<std::string>(j, "backend", path);
  p.device = field<std::string>(j, "device", path);
  if (!j.contains("render") || !j["render"].is_object())
    throw Error(printable_path(path) + ": not an octocloud part description (no 'render')");
  p.render = j["render"];
  if (int64_t(p.row_begin) + int64_t(p.rows) > int64_t(p.height) || p.spp_end < p.spp_begin ||
      p.spp_asked_end < p.spp_end)
    throw Error(printable_path(path) + ": inconsistent sizes, rows or sample range");
  return p;
}

std::string first_difference(const json& a, const json& b, const std::string& where) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string key = where.empty() ? it.key() : where + "." + it.key();
      if (!b.contains(it.key())) return key + ": missing in one part";
      const std::string d = first_difference(it.value(), b.at(it.key()), key);
      if (!d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key()))
        return (where.empty() ? it.key() : where + "." + it.key()) + ": missing in one part";
    return "";
  }
  if (a == b) return "";
  return (where.empty() ? std::string("value") : where) + ": " + a.dump() + " vs " + b.dump();
}

}  // namespace oc
