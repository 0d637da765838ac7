// The ImGui panel and the help overlay over the viewer's settings
// (app/viewer_core/view_settings.h).
#pragma once

#include "app/viewer_core/view_settings.h"
#include "app/viewer_core/wait_status.h"

namespace oc {

// The panel (one ImGui window) and the help overlay. Between ImGui::NewFrame and Render.
PanelActions draw_panel(ViewSettings& settings, const PanelInfo& info);
void draw_help_overlay(bool& open);
// One line over the image's bottom left while something is being made off the frame loop
// (nothing when idle).
void draw_wait_overlay(const WaitStatus& status);

}  // namespace oc
