// The field tables (base/field_table.h, render/scene_fields.h, app/job_fields.h) and the loops
// over them: every row reads back what it writes, every row counts in its struct's equality,
// every ranged row refuses a value outside its range naming its key, and the flags' help comes
// from the rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "app/cli.h"
#include "app/settings_json.h"

namespace oc {
namespace {

// A value of the row different from the one in `s`, inside the row's range.
template <class S>
void change(const Field<S>& f, S& s) {
  const auto other = [&](double v) {
    const double lo = std::isfinite(f.lo) ? f.lo : -4.0, hi = std::isfinite(f.hi) ? f.hi : 4.0;
    double x = lo + (hi - lo) * 0.375;
    if (x == v) x = lo + (hi - lo) * 0.625;
    return x;
  };
  std::visit(
      [&](auto m) {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, Vec3 S::*>) {
          Vec3& v = s.*m;
          for (int k = 0; k < 3; ++k) v[k] = float(other(v[k]));
        } else if constexpr (std::is_same_v<M, bool S::*>) {
          s.*m = !(s.*m);
        } else if constexpr (std::is_same_v<M, EnumAccess<S>>) {
          const uint32_t next = m.get(s) + 1;
          m.set(s, std::string(m.name(next)) == "?" ? 0u : next);
        } else if constexpr (std::is_same_v<M, uint32_t S::*> || std::is_same_v<M, int S::*>) {
          using T = std::remove_reference_t<decltype(s.*m)>;
          double x = std::floor(other(double(s.*m)));
          if (std::is_unsigned_v<T> && x < 0.0) x = double(s.*m) + 1.0;  // an unbounded count
          s.*m = T(x);
        } else {
          using T = std::remove_reference_t<decltype(s.*m)>;
          s.*m = T(other(double(s.*m)));
        }
      },
      f.member);
}

template <class S, size_t N>
void expect_rows_round_trip(const Field<S> (&table)[N], S RenderJob::*part) {
  for (const Field<S>& f : table) {
    if (!f.in_file()) continue;
    RenderJob job;
    change(f, job.*part);
    ASSERT_TRUE(field_error(f, job.*part).empty()) << f.key << ": " << field_error(f, job.*part);
    const nlohmann::json doc = job_fields_json(job);
    RenderJob back;
    read_job_fields(doc, back);
    EXPECT_TRUE(fields_equal(table, back.*part, job.*part)) << f.key << " in " << doc.dump();
    EXPECT_FALSE(fields_equal(table, back.*part, RenderJob().*part)) << f.key << " unchanged";
  }
}

TEST(SettingsFields, EveryRowReadsBackWhatItWrites) {
  expect_rows_round_trip(kSceneFields, &RenderJob::scene);
  expect_rows_round_trip(kCameraFields, &RenderJob::camera);
  expect_rows_round_trip(kFrameFields, &RenderJob::frame);
  expect_rows_round_trip(kBuildFields, &RenderJob::build);
  // The job's own rows (spp, exposure, keep_light_cache).
  for (const Field<RenderJob>& f : kJobFields) {
    RenderJob job;
    change(f, job);
    RenderJob back;
    read_job_fields(job_fields_json(job), back);
    EXPECT_TRUE(fields_equal(kJobFields, back, job)) << f.key;
  }
}

TEST(SettingsFields, EveryRowCountsInItsStructsEquality) {
  for (const Field<Scene>& f : kSceneFields) {
    Scene s;
    change(f, s);
    EXPECT_TRUE(s != Scene{}) << f.key;
    // The light cache depends on exactly the rows flagged so.
    EXPECT_EQ(!same_light_cache(s, Scene{}), (f.flags & kFieldLightCache) != 0) << f.key;
  }
  for (const Field<Camera>& f : kCameraFields) {
    Camera c;
    change(f, c);
    EXPECT_TRUE(c != Camera{}) << f.key;
  }
  for (const Field<FrameSettings>& f : kFrameFields) {
    FrameSettings fs;
    change(f, fs);
    EXPECT_TRUE(fs != FrameSettings{}) << f.key;
  }
}

TEST(SettingsFields, KeysAreUniqueAndAllKnownToTheReader) {
  std::set<std::string> seen;
  for (const std::string& k : job_file_keys()) {
    const bool size_element = k == "size";  // two rows, one array
    EXPECT_TRUE(seen.insert(k).second || size_element) << k << " twice";
  }
  // A scene file naming every key (as the writer does) passes the unknown-key check.
  RenderJob job;
  job.model = "x.obj";
  EXPECT_NO_THROW(load_scene_text(scene_json(job), "/tmp/s.json", job));
  EXPECT_THROW(check_known_keys(nlohmann::json::parse(R"({"cloud": {"alpah": 1}})"), {}), Error);
  EXPECT_THROW(check_known_keys(nlohmann::json::parse(R"({"cloud": null})"), {}), Error);
  EXPECT_NO_THROW(check_known_keys(nlohmann::json::parse(R"({"ground": null})"), {}));
}

TEST(SettingsFields, TheOpacityModelsFirstNameStillReads) {
  RenderJob job;
  job.scene.model = CloudModel::Physical;
  load_scene_text(R"({"cloud": {"model": "report"}})", "/tmp/s.json", job);
  EXPECT_EQ(job.scene.model, CloudModel::OpacityPerLeaf);
  EXPECT_NE(scene_json(job).find("\"model\": \"opacity\""), std::string::npos);
  try {
    load_scene_text(R"({"cloud": {"model": "smoke"}})", "/tmp/s.json", job);
    FAIL() << "an unknown model was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cloud.model"), std::string::npos) << e.what();
  }
}

// Every ranged row refuses a value just outside its range, with the key in the message.
template <class S, size_t N>
void expect_ranges_enforced(const Field<S> (&table)[N]) {
  for (const Field<S>& f : table) {
    if (!std::isfinite(f.lo) && !std::isfinite(f.hi)) continue;
    S s{};
    if (f.when) s.*(f.when) = true;
    // Past the bound by more than a float's rounding there (1e8 + 1 is 1e8 as a float).
    const double step = [](double b) {
      return std::max(1.0, std::fabs(b) * 1e-3);
    }(std::isfinite(f.hi) ? f.hi : f.lo);
    const double bad = std::isfinite(f.hi) ? (f.flags & kFieldHiOpen ? f.hi : f.hi + step)
                                           : (f.flags & kFieldLoOpen ? f.lo : f.lo - step);
    bool settable = true;
    std::visit(
        [&](auto m) {
          using M = decltype(m);
          if constexpr (std::is_same_v<M, Vec3 S::*>) {
            (s.*m).y = float(bad);
          } else if constexpr (std::is_same_v<M, bool S::*> || std::is_same_v<M, EnumAccess<S>>) {
            settable = false;
          } else if constexpr (std::is_same_v<M, uint32_t S::*>) {
            if (bad < 0 || bad > 4294967295.0)
              settable = false;  // no uint32 is outside
            else
              s.*m = uint32_t(bad);
          } else {
            using T = std::remove_reference_t<decltype(s.*m)>;
            s.*m = T(bad);
          }
        },
        f.member);
    if (!settable) continue;
    const std::string e = field_error(f, s);
    EXPECT_NE(e.find(f.key), std::string::npos) << f.key << " with " << bad << ": '" << e << "'";
  }
}

TEST(SettingsFields, RangesAreEnforcedAndNamed) {
  expect_ranges_enforced(kSceneFields);
  expect_ranges_enforced(kCameraFields);
  expect_ranges_enforced(kFrameFields);
  expect_ranges_enforced(kJobFields);
  Scene s;
  s.alpha = 1.5f;
  EXPECT_EQ(field_error(*find_field(kSceneFields, "cloud.alpha"), s),
            "cloud.alpha must be in [0, 1]");
  s.light_intensity.z = -1.0f;
  EXPECT_EQ(field_error(*find_field(kSceneFields, "light.intensity"), s),
            "light.intensity must be finite and >= 0 per channel (radiance x area)");
  s.sphere = false;
  s.sphere_radius = -1.0f;  // a disabled sphere's radius is not checked
  EXPECT_EQ(field_error(*find_field(kSceneFields, "sphere.radius"), s), "");
  s.sphere = true;
  EXPECT_EQ(field_error(*find_field(kSceneFields, "sphere.radius"), s),
            "sphere.radius must be finite and > 0 (world units)");
  s.g = std::nanf("");
  EXPECT_EQ(field_error(*find_field(kSceneFields, "cloud.g"), s), "cloud.g must be in (-1, 1)");
}

TEST(SettingsFields, FlagHelpComesFromTheRows) {
  Scene d;
  d.alpha = 0.35f;
  const std::string h = flag_help(kSceneFields, d, "cloud.alpha");
  EXPECT_EQ(
      h, std::string(find_field(kSceneFields, "cloud.alpha")->help) + " (in [0, 1]; default 0.35)");
  EXPECT_NE(flag_help(kSceneFields, d, "cloud.model").find("opacity | physical; default opacity"),
            std::string::npos);
  EXPECT_EQ(bound_text(1e8), "1e8");
  EXPECT_EQ(bound_text(1048576), "1048576");
  EXPECT_EQ(bound_text(0.35f), "0.3499999940395355");  // the float's double, exactly
  EXPECT_EQ(bound_text(0.02), "0.02");
}

}  // namespace
}  // namespace oc
