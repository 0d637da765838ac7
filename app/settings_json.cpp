#include "app/settings_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace oc {

namespace settings_detail {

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

// 1e39 is finite as a double but infinite as a float: refused.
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
    m << where << " must be a whole number in [" << bound_text(lo) << ", " << bound_text(hi) << "]";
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

json float_json(float f) {
  char s[32];
  for (int p = 1; p <= 9; ++p) {
    std::snprintf(s, sizeof s, "%.*g", p, double(f));
    const double d = std::strtod(s, nullptr);
    if (float(d) == f) return d;
  }
  return double(f);
}

json vec3_json(const Vec3& v) {
  return json::array({float_json(v.x), float_json(v.y), float_json(v.z)});
}

std::string section_of(const std::string& key) {
  const size_t dot = key.rfind('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

const json* lookup(const json& doc, const std::string& key) {
  const json* at = &doc;
  size_t begin = 0;
  while (true) {
    if (!at->is_object()) return nullptr;
    const size_t dot = key.find('.', begin);
    const std::string part = key.substr(begin, dot == std::string::npos ? dot : dot - begin);
    const auto it = at->find(part);
    if (it == at->end() || it->is_null()) return nullptr;
    at = &*it;
    if (dot == std::string::npos) return at;
    begin = dot + 1;
  }
}

json& slot(json& doc, const std::string& key) {
  json* at = &doc;
  size_t begin = 0;
  while (true) {
    const size_t dot = key.find('.', begin);
    at = &(*at)[key.substr(begin, dot == std::string::npos ? dot : dot - begin)];
    if (dot == std::string::npos) return *at;
    begin = dot + 1;
  }
}

}  // namespace settings_detail

using nlohmann::json;

namespace {

// Every in-file key of every table, with whether it is a section's switch.
struct KnownKey {
  std::string key;
  bool is_switch;
};
std::vector<KnownKey> known_keys() {
  std::vector<KnownKey> keys;
  RenderJob job;
  for_each_job_table(job, [&](const auto& table, auto&) {
    for (const auto& f : table)
      if (f.in_file()) keys.push_back({f.key, (f.flags & kFieldSwitch) != 0});
  });
  return keys;
}

void check_object(const json& obj, const std::string& prefix, const std::vector<KnownKey>& keys,
                  const std::vector<std::string>& extra) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string full = prefix + it.key();
    bool leaf = prefix.empty() && std::find(extra.begin(), extra.end(), full) != extra.end();
    bool section = false, switched = false;
    for (const KnownKey& k : keys) {
      leaf = leaf || k.key == full;
      if (k.key.size() > full.size() && k.key.compare(0, full.size() + 1, full + ".") == 0) {
        section = true;
        switched = switched || (k.is_switch && settings_detail::section_of(k.key) == full);
      }
    }
    if (!leaf && !section) throw Error("unknown key '" + full + "'");
    if (leaf) continue;
    if (it->is_null() && switched) continue;  // "ground": null is the ground off
    if (!it->is_object()) throw Error(full + " must be a JSON object");
    check_object(*it, full + ".", keys, extra);
  }
}

}  // namespace

std::vector<std::string> job_file_keys() {
  std::vector<std::string> out;
  for (const KnownKey& k : known_keys()) out.push_back(k.key);
  return out;
}

void check_known_keys(const json& doc, const std::vector<std::string>& extra) {
  if (!doc.is_object()) throw Error("the scene must be a JSON object");
  check_object(doc, "", known_keys(), extra);
}

json job_fields_json(const RenderJob& job) {
  json doc = json::object();
  for_each_job_table(job,
                     [&](const auto& table, const auto& part) { write_fields(table, part, doc); });
  return doc;
}

void read_job_fields(const json& doc, RenderJob& job) {
  for_each_job_table(job, [&](const auto& table, auto& part) { read_fields(table, doc, part); });
}

void check_job_fields(const RenderJob& job) {
  for_each_job_table(job, [&](const auto& table, const auto& part) { check_fields(table, part); });
}

std::string scene_keys_markdown(const RenderJob& defaults) {
  std::string out = "| key | meaning | unit | range | default |\n| --- | --- | --- | --- | --- |\n";
  const auto cell = [](std::string t) {  // a table cell: no pipes of its own
    for (size_t at = t.find('|'); at != std::string::npos; at = t.find('|', at + 2))
      t.replace(at, 1, "\\|");
    return t;
  };
  for_each_job_table(defaults, [&](const auto& table, const auto& part) {
    for (const auto& f : table) {
      if (!f.in_file() || f.index > 0) continue;  // "size" once, for both its elements
      std::string range = range_text(f);
      using S = std::decay_t<decltype(part)>;
      if (const auto* e = std::get_if<EnumAccess<S>>(&f.member)) range = e->choices();
      nlohmann::json d = f.index == 0 ? job_fields_json(defaults)[f.key] : field_json(f, part);
      std::string help = f.index == 0 ? std::string("image width and height") : f.help;
      out += "| `" + std::string(f.key) + "` | " + cell(help) + " | " + f.unit + " | " +
             cell(range) + " | `" + d.dump() + "` |\n";
    }
  });
  return out;
}

}  // namespace oc
