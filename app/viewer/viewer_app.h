// The viewer's frame loop (`while (!closed) frame();`) over its two halves: the render side
// (ViewerRender, app/viewer/viewer_render.h: renderer, display, passes, the shown image) and the
// model side (ViewerModel, app/viewer_core/viewer_model.h: builds, mesh, octree figures,
// wireframe boxes). This class owns the window, the panel and the overlay, turns input into
// ViewSettings and requests, and never touches the renderer. viewer.cpp (loop, drawing,
// screenshots), viewer_input.cpp (keys, mouse, panel actions). UI thread only.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include "app/cli.h"
#include "app/render_job.h"
#include "app/viewer/imgui_layer.h"
#include "app/viewer/viewer_handoff.h"
#include "app/viewer/viewer_render.h"
#include "app/viewer/window.h"
#include "app/viewer/wireframe.h"
#include "app/viewer_core/settings_history.h"
#include "app/viewer_core/view_settings.h"
#include "app/viewer_core/viewer_model.h"

namespace oc {

class ViewerApp {
 public:
  ViewerApp(const RenderJob& job, const ViewFlags& flags, Window& window);
  // Runs until the window closes; returns the process exit code.
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  struct ScreenshotRequest {
    bool pending = false;
    bool with_panel = false;
    std::string path;  // empty: a timestamped name in the screenshot folder
    bool on_exit = false;
  };

  void frame();
  // This frame's layout of the fb_width x fb_height framebuffer (layout_, unit_, fb_scale_).
  void update_layout(int fb_width, int fb_height);
  // viewer_input.cpp
  void handle_input(const ViewportInput& in, bool& continuous);
  // The light's handle over the image (where the light is, for a ctrl + left drag); between
  // NewFrame and Render.
  void draw_light_handle(bool show) const;
  void handle_key(const KeyEvent& key);
  void handle_actions(const PanelActions& a);
  // The octree for settings_'s resolution and fill: built, or asked first when expensive.
  void request_rebuild();
  // Ctrl+Z / Ctrl+Shift+Z: settings_ set back or forward one step (SettingsHistory).
  void apply_undo_state(const UndoState& s);
  UndoState undo_state() const;
  void frame_model();
  // The start view for the image's aspect (the job's camera, backed off until the model fits:
  // app/viewer_core/orbit_camera.h, back_off_to_fit); while the camera is still the start view,
  // it follows the image's size and the model's bounds.
  Camera start_camera() const;
  void follow_start_camera();
  double image_aspect() const;
  // viewer.cpp
  void poll_model();
  void draw(int fb_width, int fb_height);
  // Reads the framebuffer's rectangle r (top-left origin) into the request's PNG.
  void capture(const ScreenshotRequest& request, const PixelRect& r, int fb_height);
  PanelInfo panel_info(int fb_width, int fb_height) const;
  // What the viewer waits for (octree build, light cache), for the line over the image.

  RenderJob job_;
  ViewFlags flags_;
  Window& window_;
  ImGuiLayer imgui_;
  Wireframe wireframe_;
  ViewerRender render_;
  ViewerModel model_;
  ViewSettings settings_;
  ViewerHandoff handoff_;  // scene files, commands, linear images, bookmarks, turntable, File

  ViewLayout layout_;      // this frame's panel, status and image rectangles
  double unit_ = 1.0;      // framebuffer pixels per design pixel (content scale x fb_scale_)
  double fb_scale_ = 1.0;  // framebuffer pixels per window unit
  Camera start_view_;      // the start view last applied (follow_start_camera)
  bool on_start_view_ = true;
  WireRange wire_range_;        // the boxes the overlay draws this frame
  double slow_frame_ms_ = 0.0;  // OC_VIEWER_SLOW_FRAME_MS: added to every frame (tests)
  double frame_ms_ = 0.0;       // work per frame (events waited for not counted), smoothed
  bool rendered_this_frame_ = false;
  long long frames_counted_ = 0;
  long long rendering_frames_ = 0;  // frames that ran a render pass, and their work in ms
  double rendering_ms_sum_ = 0.0;
  ScreenshotRequest shot_;
  int shot_waited_ = 0;  // frames a pending screenshot waited for the preview to end
  std::string screenshot_message_;
  std::string error_;
  std::optional<std::string> pending_build_;  // an expensive build's question, waiting
  SettingsHistory history_;                   // undo / redo of the settings
  int exit_code_ = 0;
};

}  // namespace oc
