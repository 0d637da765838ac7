// Keys, mouse and panel actions -> ViewSettings and requests.
#define GLFW_INCLUDE_NONE  // GL comes from glad
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

#include "app/viewer/viewer_app.h"
#include "app/viewer_core/orbit_camera.h"

namespace oc {

void ViewerApp::handle_input(const ViewportInput& in, bool& continuous) {
  // The hand-off's keys first (bookmarks, save scene, copy command, turntable, reload); a scene
  // saved or copied has the image's size, not the window's.
  for (const KeyEvent& key : in.keys)
    if (!handoff_.handle_key(key.key, key.mods, layout_.image.w, layout_.image.h)) handle_key(key);
  if (in.orbit_dx != 0.0 || in.orbit_dy != 0.0) {
    // Drag right: the model turns right (the eye moves left); drag down: the eye rises. Half the
    // image's width is 90 degrees (framebuffer pixels -> window units by fb_scale_).
    const double rate = orbit_radians_per_unit(double(layout_.image.w) / fb_scale_);
    settings_.camera = orbit(settings_.camera, -in.orbit_dx * rate, in.orbit_dy * rate);
    continuous = true;
  }
  if (in.light_dx != 0.0 || in.light_dy != 0.0) {
    // Ctrl + left drag: the light follows the mouse around the target (the orbit's rate).
    const double rate = orbit_radians_per_unit(double(layout_.image.w) / fb_scale_);
    settings_.scene.light_position =
        orbit_light(render_.shown_camera(settings_.camera), settings_.scene.light_position,
                    in.light_dx * rate, -in.light_dy * rate);
    continuous = true;
  }
  if (in.pan_dx != 0.0 || in.pan_dy != 0.0) {
    // window units -> framebuffer pixels of the image
    settings_.camera =
        pan(settings_.camera, in.pan_dx * fb_scale_, in.pan_dy * fb_scale_, layout_.image.h);
    continuous = true;
  }
  if (in.wheel != 0.0) {
    settings_.camera = dolly(settings_.camera, in.wheel);
    continuous = true;
  }
  if (!in.dropped.empty()) model_.load(in.dropped.back(), settings_);  // the last of several files
}

void ViewerApp::draw_light_handle(bool show) const {
  if (!show || layout_.image.empty()) return;
  const PixelRect& im = layout_.image;
  const Camera view = render_.shown_camera(settings_.camera);
  const double w = double(im.w), h = double(im.h);
  double x = 0.0, y = 0.0;
  bool inside = project_to_image(view, settings_.scene.light_position, w, h, x, y);
  if (!inside) {  // behind the camera: the direction of its mirror image, on the border
    const Vec3 mirrored = view.eye * 2.0f - settings_.scene.light_position;
    if (!project_to_image(view, mirrored, w, h, x, y)) return;
    x = w - x;
    y = h - y;
  }
  const float s = float(fb_scale_ > 0.0 ? fb_scale_ : 1.0);
  const float r = ImGui::GetFontSize() * 0.6f;
  const double margin = 2.6 * double(r) * double(s);
  inside = inside && x >= margin && x <= w - margin && y >= margin && y <= h - margin;
  if (!inside) {  // off the image: on its border, towards the light
    const double cx = 0.5 * w, cy = 0.5 * h, dx = x - cx, dy = y - cy;
    const double k = std::min(std::fabs(dx) > 0.0 ? (cx - margin) / std::fabs(dx) : 1e30,
                              std::fabs(dy) > 0.0 ? (cy - margin) / std::fabs(dy) : 1e30);
    x = cx + dx * std::min(k, 1.0);
    y = cy + dy * std::min(k, 1.0);
  }
  const ImVec2 c(float(double(im.x) + x) / s, float(double(im.y) + y) / s);
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  dl->PushClipRect(ImVec2(float(im.x) / s, float(im.y) / s),
                   ImVec2(float(im.x + im.w) / s, float(im.y + im.h) / s), true);
  if (inside) dl->AddCircleFilled(c, r, IM_COL32(255, 220, 90, 220));
  dl->AddCircle(c, r * 1.6f, IM_COL32(255, 220, 90, 255), 0, 2.0f);
  const char* label = inside ? "light: ctrl + drag moves it" : "light (off the image): ctrl + drag";
  const ImVec2 size = ImGui::CalcTextSize(label);
  // The label beside the handle, kept inside the image.
  float lx = c.x + r * 2.0f, ly = c.y - 0.5f * size.y;
  lx = std::min(lx, float(im.x + im.w) / s - size.x - r);
  lx = std::max(lx, float(im.x) / s + r);
  if (lx < c.x + r * 2.0f) ly = c.y + r * 2.0f;  // no room to its right: below it
  ly = std::min(std::max(ly, float(im.y) / s + r * 2.2f), float(im.y + im.h) / s - size.y - r);
  dl->AddRectFilled(ImVec2(lx - 3.0f, ly - 1.0f), ImVec2(lx + size.x + 3.0f, ly + size.y + 1.0f),
                    IM_COL32(0, 0, 0, 160));
  dl->AddText(ImVec2(lx, ly), IM_COL32(255, 240, 180, 255), label);
  dl->PopClipRect();
}

void ViewerApp::handle_key(const KeyEvent& k) {
  switch (k.key) {
    case GLFW_KEY_ESCAPE:
      // An open popup or a field being edited takes Esc first (the habit from ImGui and Blender);
      // only then does Esc quit.
      if (!imgui_.escape_closes_something()) window_.request_close();
      break;
    case GLFW_KEY_Q:
      if (k.mods & GLFW_MOD_CONTROL) window_.request_close();  // Ctrl+Q quits, whatever is open
      break;
    case GLFW_KEY_P:
    case GLFW_KEY_F12: {
      // Shift: the other kind (the whole window instead of the image, or the other way).
      const bool with_panel = settings_.screenshot_with_panel != ((k.mods & GLFW_MOD_SHIFT) != 0);
      shot_ = ScreenshotRequest{true, with_panel, "", false};
      break;
    }
    case GLFW_KEY_Z:  // Ctrl+Z undo, Ctrl+Shift+Z redo (a text field keeps its own keys)
    case GLFW_KEY_Y:  // Ctrl+Y redo
      if (k.mods & GLFW_MOD_CONTROL) {
        const bool redo = k.key == GLFW_KEY_Y || (k.mods & GLFW_MOD_SHIFT);
        const UndoState now = undo_state();
        const std::optional<UndoState> to = redo ? history_.redo(now) : history_.undo(now);
        if (to) {
          apply_undo_state(*to);
          std::cout << "octocloud: " << (redo ? "redo" : "undo") << " (" << history_.undo_steps()
                    << " steps back, " << history_.redo_steps() << " forward)\n"
                    << std::flush;
        }
      }
      break;
    case GLFW_KEY_W:
      settings_.wireframe = !settings_.wireframe;
      break;
    case GLFW_KEY_SPACE:
      settings_.paused = !settings_.paused;
      break;
    case GLFW_KEY_H:
      settings_.show_help = !settings_.show_help;
      break;
    case GLFW_KEY_F:
      frame_model();
      break;
    case GLFW_KEY_R:
      settings_.camera = start_view_ = start_camera();
      on_start_view_ = true;
      break;
    case GLFW_KEY_TAB:
      settings_.layout.ui_hidden = !settings_.layout.ui_hidden;
      break;
    case GLFW_KEY_V:
      settings_.aov = next_aov(settings_.scene, settings_.aov);
      break;
    case GLFW_KEY_L:
      if (settings_.scene.model == CloudModel::OpacityPerLeaf)
        settings_.scene.estimator = settings_.scene.estimator == LightEstimator::LightCache
                                        ? LightEstimator::ShadowRays
                                        : LightEstimator::LightCache;
      break;
    default:
      break;
  }
}

void ViewerApp::handle_actions(const PanelActions& a) {
  if (a.dismiss_error) error_.clear();
  if (a.reset_camera) {
    settings_.camera = start_view_ = start_camera();
    on_start_view_ = true;
  }
  if (a.frame_model) frame_model();
  if (a.screenshot) shot_ = ScreenshotRequest{true, settings_.screenshot_with_panel, "", false};
  if (a.build_confirmed && pending_build_) {
    pending_build_.reset();
    model_.rebuild(settings_);
  }
  if (a.build_declined && pending_build_) {  // back to what is shown
    pending_build_.reset();
    settings_.resolution = model_.shown_resolution();
    settings_.fill = model_.shown_fill();
    settings_.volume.interpolation = model_.shown_interpolation();
  }
  if (a.rebuild) request_rebuild();
  handoff_.apply(a.file, layout_.image.w, layout_.image.h);  // a saved scene: the image's size
}

void ViewerApp::request_rebuild() {
  // An expensive build (BuildForecast::needs_confirmation) waits for the user's answer.
  const std::optional<BuildForecast> f = model_.forecast(settings_);
  if (f && f->needs_confirmation()) {
    pending_build_ = f->question(settings_.resolution, settings_.fill);
    std::cout << "octocloud: " << *pending_build_ << " (waiting for Build or Cancel)\n"
              << std::flush;
  } else {
    pending_build_.reset();
    model_.rebuild(settings_);
  }
}

UndoState ViewerApp::undo_state() const {
  UndoState u;
  u.scene = settings_.scene;
  u.resolution = settings_.resolution;
  u.fill = settings_.fill;
  u.interpolation = settings_.volume.interpolation;
  u.exposure = settings_.exposure;
  u.target_spp = settings_.target_spp;
  return u;
}

void ViewerApp::apply_undo_state(const UndoState& u) {
  const bool octree = u.resolution != settings_.resolution || u.fill != settings_.fill ||
                      u.interpolation != settings_.volume.interpolation;
  settings_.scene = u.scene;
  settings_.resolution = u.resolution;
  settings_.fill = u.fill;
  settings_.volume.interpolation = u.interpolation;
  settings_.exposure = u.exposure;
  settings_.target_spp = u.target_spp;
  if (octree) request_rebuild();
}

double ViewerApp::image_aspect() const {
  const PixelRect& r = layout_.image;
  return r.empty() ? 1.0 : double(r.w) / double(r.h);
}

void ViewerApp::frame_model() {
  if (layout_.image.empty()) return;
  settings_.camera =
      frame_box(settings_.camera, model_.bounds_lo(), model_.bounds_hi(), image_aspect());
}

Camera ViewerApp::start_camera() const {
  if (!model_.has_octree() || layout_.image.empty()) return job_.camera;
  return back_off_to_fit(job_.camera, model_.bounds_lo(), model_.bounds_hi(), image_aspect());
}

void ViewerApp::follow_start_camera() {
  // Any move (drag, wheel, F, the fov slider) leaves the start view; R returns to it.
  if (on_start_view_ && !(settings_.camera == start_view_)) on_start_view_ = false;
  if (!on_start_view_) return;
  settings_.camera = start_view_ = start_camera();
}

}  // namespace oc
