// Field tables (base/field_table.h) to and from JSON, in the scene file's vocabulary: the scene
// reader and writer, a split render's identity and the --stats echo are these loops. Host code.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/job_fields.h"
#include "base/field_table.h"

namespace oc {

namespace settings_detail {
using nlohmann::json;
// Each value's type (and a count's range) checked as it is read, naming the key; a number beyond
// the float range is refused, not turned into an infinity.
Vec3 vec3_of(const json& j, const std::string& where);
double number_of(const json& j, const std::string& where);
float float_of(const json& j, const std::string& where);
uint32_t count_of(const json& j, const std::string& where, double lo, double hi);
std::string string_of(const json& j, const std::string& where);
bool bool_of(const json& j, const std::string& where);
// The shortest decimal that reads back to f (strtof, and float(strtod) as the reader does).
json float_json(float f);
json vec3_json(const Vec3& v);
// The value at a dotted key ("cloud.alpha"), or null when it or its section is absent or null.
const json* lookup(const json& doc, const std::string& key);
// The slot at a dotted key, made (with its sections) when absent.
json& slot(json& doc, const std::string& key);
std::string section_of(const std::string& key);  // "cloud" of "cloud.alpha", "" at the top
}  // namespace settings_detail

// Reads the fields of `table` present in `doc` into `s` (absent keys keep their values).
// Throws oc::Error naming the key on a value of the wrong type.
template <class S, size_t N>
void read_fields(const Field<S> (&table)[N], const nlohmann::json& doc, S& s) {
  using namespace settings_detail;
  for (const Field<S>& f : table) {
    if (!f.in_file()) continue;
    const std::string key = f.key;
    if (f.flags & kFieldSwitch) {  // a null section is off, one without the key is on
      const std::string section = section_of(key);
      if (doc.contains(section)) {
        const json& sec = doc[section];
        if (sec.is_null() || (sec.is_object() && !sec.contains(key.substr(section.size() + 1))))
          s.*std::get<bool S::*>(f.member) = !sec.is_null();
      }
    }
    const json* v = lookup(doc, key);
    if (!v) continue;
    std::string where = key;
    if (f.index >= 0) {
      size_t elements = 0;
      for (const Field<S>& g : table) elements += key == g.key;
      if (!v->is_array() || v->size() != elements)
        throw Error(key + " must be an array of " + std::to_string(elements) + " numbers");
      v = &(*v)[size_t(f.index)];
      where += "[" + std::to_string(f.index) + "]";
    }
    std::visit(
        [&](auto m) {
          using M = decltype(m);
          if constexpr (std::is_same_v<M, float S::*>) {
            s.*m = float_of(*v, where);
          } else if constexpr (std::is_same_v<M, double S::*>) {
            s.*m = number_of(*v, where);
          } else if constexpr (std::is_same_v<M, Vec3 S::*>) {
            s.*m = vec3_of(*v, where);
          } else if constexpr (std::is_same_v<M, bool S::*>) {
            s.*m = bool_of(*v, where);
          } else if constexpr (std::is_same_v<M, uint32_t S::*>) {
            s.*m = count_of(*v, where, f.lo, f.hi);
          } else if constexpr (std::is_same_v<M, int S::*>) {
            s.*m = int(count_of(*v, where, f.lo, f.hi));
          } else {
            m.set(s, m.parse(string_of(*v, where), where.c_str()));
          }
        },
        f.member);
  }
}

// One field's value as the scene file writes it: floats as the shortest decimal that reads back,
// enums by name.
template <class S>
nlohmann::json field_json(const Field<S>& f, const S& s) {
  using namespace settings_detail;
  return std::visit(
      [&](auto m) -> json {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, float S::*>) {
          return float_json(s.*m);
        } else if constexpr (std::is_same_v<M, Vec3 S::*>) {
          return vec3_json(s.*m);
        } else if constexpr (std::is_same_v<M, EnumAccess<S>>) {
          return m.name(m.get(s));
        } else {
          return s.*m;  // a double as the shortest text that reads back to it
        }
      },
      f.member);
}

// Writes every field of `table` that belongs in a file into `doc`, nested by key.
template <class S, size_t N>
void write_fields(const Field<S> (&table)[N], const S& s, nlohmann::json& doc) {
  for (const Field<S>& f : table) {
    if (!f.in_file()) continue;
    nlohmann::json& at = settings_detail::slot(doc, f.key);
    if (f.index >= 0)
      at[size_t(f.index)] = field_json(f, s);
    else
      at = field_json(f, s);
  }
}

// The scene-file keys of every table of a job (and their sections), for the unknown-key check.
std::vector<std::string> job_file_keys();
// Refuses a key of `doc` that no table (nor `extra`, top-level keys read by hand) names, and a
// section that is not an object (null only where the section has an `enabled` switch).
void check_known_keys(const nlohmann::json& doc, const std::vector<std::string>& extra);

// Every table's fields of `job` (the scene file's keys but the model); read_job_fields of it
// gives the same job.
nlohmann::json job_fields_json(const RenderJob& job);
void read_job_fields(const nlohmann::json& doc, RenderJob& job);
// Throws oc::Error naming the first field of `job` outside its range.
void check_job_fields(const RenderJob& job);

// Every scene-file key as a Markdown table (key, meaning, unit, range or choices, default), the
// defaults those of `defaults` (the default scene): `octocloud scene-keys`, the README's table.
std::string scene_keys_markdown(const RenderJob& defaults);

// A flag's help from its row: "what it does (unit; range; default D)", D the value in
// `defaults` (the default scene's).
template <class S, size_t N>
std::string flag_help(const Field<S> (&table)[N], const S& defaults, const char* key,
                      int index = -1) {
  const Field<S>& f = field_row(table, key, index);
  const nlohmann::json d = field_json(f, defaults);
  std::string default_text;  // a Vec3 as the flag takes it: x,y,z
  for (const nlohmann::json& x : d.is_array() ? d : nlohmann::json::array({d}))
    default_text +=
        (default_text.empty() ? "" : ",") + (x.is_string()    ? x.get<std::string>()
                                             : x.is_boolean() ? x.dump()
                                                              : bound_text(x.get<double>()));
  std::string extra;
  auto add = [&](const std::string& part) {
    if (!part.empty()) extra += (extra.empty() ? "" : "; ") + part;
  };
  add(f.unit);
  add(range_text(f));
  if (const auto* e = std::get_if<EnumAccess<S>>(&f.member)) add(e->choices());
  if (!default_text.empty()) add("default " + default_text);
  return std::string(f.help) + (extra.empty() ? "" : " (" + extra + ")");
}

}  // namespace oc
