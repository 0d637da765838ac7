// Keys, mouse and panel actions -> ViewSettings and requests.
#define GLFW_INCLUDE_NONE  // GL comes from glad
#include <GLFW/glfw3.h>

#include "app/viewer/viewer_app.h"
#include "app/viewer_core/orbit_camera.h"

namespace oc {

namespace {
constexpr double kOrbitRadiansPerUnit = 0.008;  // left drag: radians per window unit
}  // namespace

void ViewerApp::handle_input(const ViewportInput& in, int fw, int fh, bool& continuous) {
  for (size_t i = 0; i < in.keys.size(); ++i) {
    const int mods = i < in.key_mods.size() ? in.key_mods[i] : 0;
    if (!handoff_.handle_key(in.keys[i], mods, fw, fh)) handle_key(in.keys[i], fw, fh);
  }
  if (in.orbit_dx != 0.0 || in.orbit_dy != 0.0) {
    // Drag right: the model turns right (the eye moves left); drag down: the eye rises.
    settings_.camera = orbit(settings_.camera, -in.orbit_dx * kOrbitRadiansPerUnit,
                             in.orbit_dy * kOrbitRadiansPerUnit);
    continuous = true;
  }
  if (in.pan_dx != 0.0 || in.pan_dy != 0.0) {
    const double s = window_.framebuffer_scale();  // window units -> framebuffer pixels
    settings_.camera = pan(settings_.camera, in.pan_dx * s, in.pan_dy * s, fh);
    continuous = true;
  }
  if (in.wheel != 0.0) {
    settings_.camera = dolly(settings_.camera, in.wheel);
    continuous = true;
  }
  if (!in.dropped.empty()) model_.load(in.dropped.back(), settings_);  // the last of several files
}

void ViewerApp::handle_key(int key, int fw, int fh) {
  switch (key) {
    case GLFW_KEY_ESCAPE:
      window_.request_close();
      break;
    case GLFW_KEY_P:
    case GLFW_KEY_F12:
      shot_ = ScreenshotRequest{true, settings_.screenshot_with_panel, "", false};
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
      frame_model(fw, fh);
      break;
    case GLFW_KEY_R:
      settings_.camera = job_.camera;
      break;
    default:
      break;
  }
}

void ViewerApp::handle_actions(const PanelActions& a, int fw, int fh) {
  if (a.dismiss_error) error_.clear();
  if (a.reset_camera) settings_.camera = job_.camera;
  if (a.frame_model) frame_model(fw, fh);
  if (a.screenshot) shot_ = ScreenshotRequest{true, settings_.screenshot_with_panel, "", false};
  if (a.rebuild) model_.rebuild(settings_);
  handoff_.apply(a.file, fw, fh);
}

void ViewerApp::frame_model(int fw, int fh) {
  if (fw <= 0 || fh <= 0) return;
  settings_.camera =
      frame_box(settings_.camera, model_.bounds_lo(), model_.bounds_hi(), double(fw) / double(fh));
}

}  // namespace oc
