#include "app/viewer_core/status_line.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace oc {

std::string status_line(const PanelInfo& info, const ViewSettings& s) {
  char buf[256];
  const char* state = s.paused ? " (paused)" : (info.spp_done >= s.target_spp ? " (done)" : "");
  std::snprintf(buf, sizeof(buf), "%u / %u spp%s | frame %.0f ms, pass %.0f ms | %.2f M samples/s",
                info.spp_done, s.target_spp, state, info.ms_per_frame, info.pass_ms,
                info.samples_per_second * 1e-6);
  std::string line = buf;
  // The time to the target at the current rate, once the full-size image accumulates (not while
  // moving, paused or done): "about 40 s to 64 spp".
  const double pixels = double(info.image_width) * double(info.image_height);
  const bool full_size =
      info.render_width == info.image_width && info.render_height == info.image_height;
  if (!s.paused && info.spp_done < s.target_spp && pixels > 0 && full_size &&
      info.samples_per_second > 0) {
    const double left = double(s.target_spp - info.spp_done) * pixels / info.samples_per_second;
    if (left < 90.0)
      std::snprintf(buf, sizeof(buf), " | about %.0f s to %u spp", std::max(1.0, left),
                    s.target_spp);
    else if (left < 5400.0)
      std::snprintf(buf, sizeof(buf), " | about %.0f min to %u spp", left / 60.0, s.target_spp);
    else
      std::snprintf(buf, sizeof(buf), " | about %.1f h to %u spp", left / 3600.0, s.target_spp);
    line += buf;
  }
  if (!info.preview.empty()) line += " | " + info.preview;
  // The error the image has now, estimated from its own noise: when to stop.
  if (info.relmse_estimate >= 0.0) {
    std::snprintf(buf, sizeof(buf), " | est. relMSE %.1e", info.relmse_estimate);
    line += buf;
  }
  if (info.building) {
    const int pct = int(std::lround(100.0 * double(info.build_progress)));
    std::snprintf(buf, sizeof(buf), " | %s %d%%",
                  info.build_stage.empty() ? "building" : info.build_stage.c_str(), pct);
    line += buf;
  }
  if (!info.background_status.empty()) line += " | " + info.background_status;
  return line;
}

}  // namespace oc
