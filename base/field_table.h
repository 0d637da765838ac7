// Field tables: one row a field of a settings struct (Scene, Camera, FrameSettings, the build's
// and the job's options), as the enum-name tables (base/enum_names.h) describe enums. A row says
// the field's scene-file key, its member, its valid range, its unit, a one-line description and
// whether the light cache reads it. The scene reader and writer, the range checks, a split
// render's identity, the --stats echo, operator== and same_light_cache are loops over the rows
// (app/settings_json.h, render/scene_fields.h); the CLI's help and the panel's ranges and
// tooltips read the same rows. Adding a setting: one struct line, one row; the guard beside each
// table (field_count == rows) fails to compile when a field has no row. Host code.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <variant>

#include "base/check.h"
#include "base/enum_names.h"
#include "base/field_count.h"
#include "base/vec3.h"

namespace oc {

constexpr double kUnbounded = std::numeric_limits<double>::infinity();

enum FieldFlag : uint32_t {
  kFieldLoOpen = 1u << 0,      // the range excludes lo
  kFieldHiOpen = 1u << 1,      // the range excludes hi
  kFieldLightCache = 1u << 2,  // the per-leaf light cache reads it (same_light_cache)
  // The `enabled` of a section ("ground.enabled"): a null section reads as false, a section
  // without the key as true.
  kFieldSwitch = 1u << 3,
  kFieldNotInFile = 1u << 4,  // compared, never read or written (a part's rows, a derived flag)
  kFieldLogUi = 1u << 5,      // the panel's slider is logarithmic
};

// An enum member, reached through functions (the enum's own type stays out of the variant).
template <class S>
struct EnumAccess {
  uint32_t (*get)(const S&);
  void (*set)(S&, uint32_t);
  const char* (*name)(uint32_t);
  // The value named `text`, or oc::Error "unknown <what> 'text' (expected a or b)".
  uint32_t (*parse)(const std::string& text, const char* what);
  std::string (*choices)();  // "a | b | c"
};

namespace detail {
template <class M>
struct MemberOf;
template <class S, class T>
struct MemberOf<T S::*> {
  using Struct = S;
  using Type = T;
};
}  // namespace detail

// The EnumAccess of `Member` (a pointer to an enum member), named by the table `Names`.
template <auto Member, const auto& Names>
constexpr auto enum_access() {
  using S = typename detail::MemberOf<decltype(Member)>::Struct;
  using E = typename detail::MemberOf<decltype(Member)>::Type;
  return EnumAccess<S>{
      [](const S& s) { return uint32_t(s.*Member); }, [](S& s, uint32_t v) { s.*Member = E(v); },
      [](uint32_t v) { return enum_name(Names, E(v)); },
      [](const std::string& text, const char* what) {
        return uint32_t(parse_enum(Names, text, what));
      },
      []() {  // each value once, by its first name (a later one is an older spelling)
        std::string all;
        for (size_t i = 0; i < std::size(Names); ++i) {
          bool first = true;
          for (size_t k = 0; k < i; ++k) first = first && !(Names[k].value == Names[i].value);
          if (first) all += (all.empty() ? "" : " | ") + std::string(Names[i].name);
        }
        return all;
      }};
}

template <class S>
using FieldMember = std::variant<float S::*, double S::*, Vec3 S::*, bool S::*, uint32_t S::*,
                                 int S::*, EnumAccess<S>>;

template <class S>
struct Field {
  const char* key;  // the scene file's key, dotted for sections: "cloud.alpha"
  FieldMember<S> member;
  const char* help;                          // one line: what it does to the picture
  const char* unit = "";                     // "world units", "degrees", "" where none
  double lo = -kUnbounded, hi = kUnbounded;  // valid range (each channel of a Vec3)
  uint32_t flags = 0;
  int index = -1;              // >= 0: element `index` of the array at `key` ("size")
  bool S::*when = nullptr;     // checked only where this is true (a disabled sphere's radius)
  float ui_lo = 0, ui_hi = 0;  // the panel's slider range where it is narrower than the valid one

  constexpr Field(const char* k, FieldMember<S> m, const char* h) : key(k), member(m), help(h) {}
  constexpr Field with_unit(const char* u) const {
    Field f = *this;
    f.unit = u;
    return f;
  }
  constexpr Field in(double l, double h, uint32_t open = 0) const {
    Field f = *this;
    f.lo = l;
    f.hi = h;
    f.flags |= open;
    return f;
  }
  constexpr Field flagged(uint32_t add) const {
    Field f = *this;
    f.flags |= add;
    return f;
  }
  constexpr Field element(int i) const {
    Field f = *this;
    f.index = i;
    return f;
  }
  constexpr Field only_when(bool S::*w) const {
    Field f = *this;
    f.when = w;
    return f;
  }
  constexpr Field ui(float l, float h, uint32_t add = 0) const {
    Field f = *this;
    f.ui_lo = l;
    f.ui_hi = h;
    f.flags |= add;
    return f;
  }
  bool in_file() const { return !(flags & kFieldNotInFile); }
  float panel_lo() const { return ui_lo != ui_hi ? ui_lo : float(lo); }
  float panel_hi() const { return ui_lo != ui_hi ? ui_hi : float(hi); }
};

// A number as help and messages write it: the shortest text that reads back ("0.35", "0",
// "1048576"), a whole power of ten from a million on as "1e8".
inline std::string bound_text(double v) {
  char s[40];
  if (v == std::floor(v) && std::fabs(v) < 1e15) {
    const double l = std::log10(std::fabs(v));
    if (std::fabs(v) >= 1e6 && l == std::floor(l)) {
      std::snprintf(s, sizeof s, "%se%d", v < 0 ? "-1" : "1", int(l));
    } else {
      std::snprintf(s, sizeof s, "%.0f", v);
    }
    return s;
  }
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(s, sizeof s, "%.*g", p, v);
    if (std::strtod(s, nullptr) == v) break;
  }
  return s;
}

// "in [0, 1]", "in (-1, 1)", ">= 0", "> 0"; "" for an unbounded field.
template <class S>
std::string range_text(const Field<S>& f) {
  const bool lo = std::isfinite(f.lo), hi = std::isfinite(f.hi);
  if (lo && hi)
    return "in " + std::string(f.flags & kFieldLoOpen ? "(" : "[") + bound_text(f.lo) + ", " +
           bound_text(f.hi) + (f.flags & kFieldHiOpen ? ")" : "]");
  if (lo) return std::string(f.flags & kFieldLoOpen ? "> " : ">= ") + bound_text(f.lo);
  if (hi) return std::string(f.flags & kFieldHiOpen ? "< " : "<= ") + bound_text(f.hi);
  return "";
}

// Within the field's range, and finite: no setting is meant to be infinite or NaN.
template <class S>
bool value_in_range(const Field<S>& f, double v) {
  if (!std::isfinite(v)) return false;
  const bool lo_ok = (f.flags & kFieldLoOpen) ? v > f.lo : v >= f.lo;
  const bool hi_ok = (f.flags & kFieldHiOpen) ? v < f.hi : v <= f.hi;
  return lo_ok && hi_ok && !std::isnan(v);
}

// "" when the field's value in `s` is valid, else the message ("cloud.alpha must be in [0, 1]").
template <class S>
std::string field_error(const Field<S>& f, const S& s) {
  if (f.when && !(s.*(f.when))) return "";
  const std::string must =
      std::string(f.key) + (f.index >= 0 ? "[" + std::to_string(f.index) + "]" : "") + " must be ";
  const std::string unit = *f.unit ? std::string(" (") + f.unit + ")" : std::string();
  // "finite and >= 0", "in [0, 1]", "finite"
  const std::string range =
      !std::isfinite(f.hi)
          ? std::string("finite") + (std::isfinite(f.lo) ? " and " + range_text(f) : "")
          : range_text(f);
  return std::visit(
      [&](auto m) -> std::string {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, Vec3 S::*>) {
          const Vec3& v = s.*m;
          for (int k = 0; k < 3; ++k)
            if (!value_in_range(f, double(v[k]))) return must + range + " per channel" + unit;
          return "";
        } else if constexpr (std::is_same_v<M, bool S::*> || std::is_same_v<M, EnumAccess<S>>) {
          return "";
        } else {
          return value_in_range(f, double(s.*m)) ? "" : must + range + unit;
        }
      },
      f.member);
}

// Throws oc::Error with the first field of `s` out of its range.
template <class S, size_t N>
void check_fields(const Field<S> (&table)[N], const S& s) {
  for (const Field<S>& f : table) {
    const std::string e = field_error(f, s);
    if (!e.empty()) throw Error(e);
  }
}

// Whether a and b are equal in every field whose flags include all of `required` (exactly: a
// float compares with ==, so -0 == 0 and NaN differs from itself, as a render would see them).
template <class S, size_t N>
bool fields_equal(const Field<S> (&table)[N], const S& a, const S& b, uint32_t required = 0) {
  for (const Field<S>& f : table) {
    if ((f.flags & required) != required) continue;
    const bool same = std::visit(
        [&](auto m) {
          using M = decltype(m);
          if constexpr (std::is_same_v<M, Vec3 S::*>) {
            return (a.*m).x == (b.*m).x && (a.*m).y == (b.*m).y && (a.*m).z == (b.*m).z;
          } else if constexpr (std::is_same_v<M, EnumAccess<S>>) {
            return m.get(a) == m.get(b);
          } else {
            return a.*m == b.*m;
          }
        },
        f.member);
    if (!same) return false;
  }
  return true;
}

// Whether `table` has a row for every field of S: the guard beside each table,
// static_assert(covers_every_field(kSceneFields), ...), which fails to compile when a field is
// added to the struct without its row.
template <class S, size_t N>
constexpr bool covers_every_field(const Field<S> (&)[N], size_t not_settings = 0) {
  return field_count<S>() == N + not_settings;
}

// The row whose key (and element) is `key`, or null (field_row: or oc::Error).
template <class S, size_t N>
const Field<S>* find_field(const Field<S> (&table)[N], const std::string& key, int index = -1) {
  for (const Field<S>& f : table)
    if (key == f.key && f.index == index) return &f;
  return nullptr;
}
template <class S, size_t N>
const Field<S>& field_row(const Field<S> (&table)[N], const char* key, int index = -1) {
  const Field<S>* f = find_field(table, key, index);
  if (!f) throw Error(std::string("no field row for ") + key);
  return *f;
}

}  // namespace oc
