#include "app/viewer_core/status_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace oc {

std::vector<StatusPart> status_parts(const PanelInfo& info, const ViewSettings& s) {
  std::vector<StatusPart> parts;
  char buf[256];
  const char* state = s.paused ? " (paused)" : (info.spp_done >= s.target_spp ? " (done)" : "");
  std::snprintf(buf, sizeof(buf), "%u / %u spp%s", info.spp_done, s.target_spp, state);
  parts.push_back({buf, 0});
  std::snprintf(buf, sizeof(buf), "frame %.0f ms, pass %.0f ms", info.ms_per_frame, info.pass_ms);
  parts.push_back({buf, 4});
  std::snprintf(buf, sizeof(buf), "%.2f M samples/s", info.samples_per_second * 1e-6);
  parts.push_back({buf, 3});
  // The time to the target at the current rate, once the full-size image accumulates (not while
  // moving, paused or done): "about 40 s to 64 spp".
  const double pixels = double(info.image_width) * double(info.image_height);
  const bool full_size =
      info.render_width == info.image_width && info.render_height == info.image_height;
  if (!s.paused && info.spp_done < s.target_spp && pixels > 0 && full_size &&
      info.samples_per_second > 0) {
    const double left = double(s.target_spp - info.spp_done) * pixels / info.samples_per_second;
    if (left < 90.0)
      std::snprintf(buf, sizeof(buf), "about %.0f s to %u spp", std::max(1.0, left), s.target_spp);
    else if (left < 5400.0)
      std::snprintf(buf, sizeof(buf), "about %.0f min to %u spp", left / 60.0, s.target_spp);
    else
      std::snprintf(buf, sizeof(buf), "about %.1f h to %u spp", left / 3600.0, s.target_spp);
    parts.push_back({buf, 2});
  }
  if (!info.preview.empty()) parts.push_back({info.preview, 1});
  // The error the image has now, estimated from its own noise: when to stop.
  if (info.relmse_estimate >= 0.0) {
    std::snprintf(buf, sizeof(buf), "est. relMSE %.1e", info.relmse_estimate);
    parts.push_back({buf, 1});
  }
  if (info.building) {
    const int pct = int(std::lround(100.0 * double(info.build_progress)));
    std::snprintf(buf, sizeof(buf), "%s %d%%",
                  info.build_stage.empty() ? "building" : info.build_stage.c_str(), pct);
    parts.push_back({buf, 1});
  }
  if (!info.background_status.empty()) parts.push_back({info.background_status, 2});
  return parts;
}

namespace {
std::string join_parts(const std::vector<StatusPart>& parts, const std::vector<bool>& shown) {
  std::string line;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (!shown[i]) continue;
    if (!line.empty()) line += " | ";
    line += parts[i].text;
  }
  return line;
}
}  // namespace

std::string status_line(const PanelInfo& info, const ViewSettings& s) {
  const std::vector<StatusPart> parts = status_parts(info, s);
  return join_parts(parts, std::vector<bool>(parts.size(), true));
}

std::string fit_status_line(const std::vector<StatusPart>& parts, float width,
                            const std::function<float(const std::string&)>& measure) {
  std::vector<bool> shown(parts.size(), true);
  std::string line = join_parts(parts, shown);
  while (measure(line) > width) {
    // The rightmost of the highest-ranked parts still shown, rank 0 never.
    size_t drop = parts.size();
    for (size_t i = 0; i < parts.size(); ++i)
      if (shown[i] && parts[i].rank > 0 &&
          (drop == parts.size() || parts[i].rank >= parts[drop].rank))
        drop = i;
    if (drop == parts.size()) break;  // only rank 0 left: shown as it is (cut at the edge)
    shown[drop] = false;
    line = join_parts(parts, shown);
  }
  return line;
}

}  // namespace oc
