// The viewer's hand-off to batch renders and its File work, beside the frame loop
// (app/viewer/viewer_app.h): save the scene file of what is shown (Ctrl+S), copy the equivalent
// `octocloud render` command (Ctrl+C), linear PFM and EXR beside each PNG screenshot, camera
// bookmarks (1-4 recall, Ctrl+1-4 save), the turntable auto-orbit (T), open by path, recent
// models and reload (F5), and the toasts over the image that say where every save went and why
// a model did not load. Each key maps to one named action, so keys can move to any dispatcher.
// UI thread only.
#pragma once

#include <chrono>
#include <string>

#include "app/cli.h"
#include "app/viewer/viewer_render.h"
#include "app/viewer/window.h"
#include "app/viewer_core/bookmarks.h"
#include "app/viewer_core/recent_models.h"
#include "app/viewer_core/scene_snapshot.h"
#include "app/viewer_core/toasts.h"
#include "app/viewer_core/view_settings.h"
#include "app/viewer_core/viewer_model.h"

namespace oc {

class ViewerHandoff {
 public:
  ViewerHandoff(const ViewFlags& flags, ViewSettings& settings, ViewerModel& model,
                ViewerRender& render, Window& window);

  // A key of this part (with its GLFW_MOD_* bits): runs its action and returns true.
  bool handle_key(int key, int mods, int fb_width, int fb_height);
  // The File section's requests.
  void apply(const FileActions& a, int fb_width, int fb_height);
  // Once a frame before rendering: turns the camera while the turntable is on (continuous set,
  // so the moving preview applies).
  void advance(bool& continuous);
  // After ViewerModel::poll: a refused or failed load shows over the image and on stderr; a new
  // model goes into the recent list.
  void on_model_change(ViewerModel::Change c);
  // After a PNG screenshot at png_path: the accumulated linear image beside it (.pfm and, where
  // built with OpenEXR, .exr; paths on stdout) and one toast naming what was written.
  void after_screenshot(const std::string& png_path);
  void fill(FileInfo& f) const;
  Toasts& toasts() { return toasts_; }
  // The toasts, errors and messages alike: in the docked panel's footer (toast_footer's height,
  // which the panel keeps free: the sections scroll above it) when the panel is open, else over
  // the image's foot; never over a control or the status strip. Rectangles in framebuffer pixels
  // (top-left origin), fb_scale framebuffer pixels per ImGui unit. Between NewFrame and Render.
  float toast_footer(const PixelRect& panel, double fb_scale);
  void draw_toasts(const PixelRect& panel, bool panel_open, const PixelRect& image,
                   double fb_scale);

  // The named actions (keys and panel buttons).
  std::string save_scene(int fb_width, int fb_height);  // returns the path ("" on failure)
  // On quitting with `seconds` of samples on screen: the view's settings written to
  // recovery_scene_path() and said on stderr, so nothing of the work is lost by accident.
  void save_recovery_scene(int fb_width, int fb_height, double seconds);
  void copy_command(int fb_width, int fb_height);
  void open_model(const std::string& path);
  void reload_model();
  void save_bookmark(int slot);
  void recall_bookmark(int slot);
  void toggle_turntable();

 private:
  using Clock = std::chrono::steady_clock;
  const ViewFlags& flags_;
  ViewSettings& settings_;
  ViewerModel& model_;
  ViewerRender& render_;
  Window& window_;
  CameraBookmarks bookmarks_;
  RecentModels recent_;
  ShownView shown_view(int fb_width, int fb_height) const;  // what a saved scene holds
  Toasts toasts_;
  bool turntable_ = false;
  float turntable_deg_per_s_ = 30.0f;
  Clock::time_point last_advance_{};
  bool first_result_ = true;  // the start model's result (ViewerModel prints its error itself)
  std::string last_scene_, last_command_;
};

}  // namespace oc
