// The ImGui panel docked at the window's left side, the status line over the image and the help
// overlay, over the viewer's settings (app/viewer_core/view_settings.h).
#pragma once

#include "app/viewer_core/panel_layout.h"
#include "app/viewer_core/view_settings.h"

namespace oc {

// Where this frame's parts go (app/viewer_core/panel_layout.h). ImGui's units are window units:
// framebuffer pixels / fb_scale.
struct PanelFrame {
  ViewLayout layout;
  double fb_scale = 1.0;  // framebuffer pixels per window unit
  double unit = 1.0;      // framebuffer pixels per design pixel
  int fb_width = 0;
  // Window units kept free at the docked panel's foot for the messages (the toasts): the sections
  // scroll above it, so a message never covers a control.
  float footer = 0.0f;
};

// The docked panel (or its collapsed strip) with its splitter, the status line with the AOV
// legend, and the help overlay. Between ImGui::NewFrame and Render. Nothing when the layout
// hides them.
PanelActions draw_panel(ViewSettings& settings, const PanelInfo& info, const PanelFrame& frame);
void draw_status_bar(const ViewSettings& settings, const PanelInfo& info, const PanelFrame& frame);
void draw_help_overlay(bool& open);

}  // namespace oc
