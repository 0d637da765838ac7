// The one line over the image: samples per pixel done and targeted, frame and pass time, the
// sample rate, the time to the target at that rate, and what is being built in the background (the
// octree build's stage and progress, and whatever else a worker reports in
// PanelInfo::background_status). Pure text, no GL.
#pragma once

#include <string>

#include "app/viewer_core/view_settings.h"

namespace oc {

// e.g. "12 / 64 spp | frame 31 ms, pass 28 ms | 1.25 M samples/s | about 16 s to 64 spp |
// est. relMSE 2.3e-03 | building octree 40%".
std::string status_line(const PanelInfo& info, const ViewSettings& settings);

}  // namespace oc
