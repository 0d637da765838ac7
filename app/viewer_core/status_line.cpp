#include "app/viewer_core/status_line.h"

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
