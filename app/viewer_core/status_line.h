// The one line over the image: samples per pixel done and targeted, frame and pass time, the
// sample rate, the time to the target at that rate, and what is being built in the background (the
// octree build's stage and progress, and whatever else a worker reports in
// PanelInfo::background_status); in a narrow window the least needed parts are left out. Pure
// text, no GL.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "app/viewer_core/view_settings.h"

namespace oc {

// One part of the status line: its text, and its rank when the bar is too narrow for the whole
// line (0: always shown; the highest rank is left out first).
struct StatusPart {
  std::string text;
  int rank;
};

// The parts in the order shown: spp done and targeted (rank 0), frame and pass time (4), the
// sample rate (3), the time to the target (2), the preview mode's label (1), the estimated error
// (1), the octree build's stage (1) and the background work (2).
std::vector<StatusPart> status_parts(const PanelInfo& info, const ViewSettings& settings);

// The parts joined by " | ", e.g. "12 / 64 spp | frame 31 ms, pass 28 ms | 1.25 M samples/s |
// about 16 s to 64 spp | est. relMSE 2.3e-03 | building octree 40%".
std::string status_line(const PanelInfo& info, const ViewSettings& settings);

// The line of `parts` that fits `width` as `measure` (a text's width, the bar's units) sees it:
// the parts of the highest rank left out first (of equal ranks the rightmost), never rank 0.
std::string fit_status_line(const std::vector<StatusPart>& parts, float width,
                            const std::function<float(const std::string&)>& measure);

}  // namespace oc
