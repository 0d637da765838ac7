// The GLFW window with an OpenGL 3.3 core context (loader: glad, generated at build time), and the
// input the viewer's camera and keys read. Callbacks forward to Dear ImGui's GLFW backend first;
// the viewer only sees mouse drags that start outside ImGui's windows (io.WantCaptureMouse) and
// keys pressed while no text field has the keyboard (io.WantTextInput), queued as they arrive
// (app/viewer_core/key_queue.h) so that no tap is lost in a slow frame. Coordinates: window
// (screen) units, origin top-left, y down; the framebuffer can be larger (high-DPI), see
// framebuffer_scale().
#pragma once

#include <string>
#include <vector>

#include "app/viewer_core/key_queue.h"

struct GLFWwindow;

namespace oc {

// What happened in the viewport since the last take_input().
struct ViewportInput {
  double orbit_dx = 0, orbit_dy = 0;  // left drag, window units
  double pan_dx = 0, pan_dy = 0;      // right or middle drag (or shift + left), window units
  double light_dx = 0, light_dy = 0;  // ctrl + left drag (moves the light), window units
  bool ctrl_held = false;             // Ctrl is down now (the light's handle shows)
  double wheel = 0;                   // wheel steps, positive = away from the user
  std::vector<KeyEvent> keys;         // presses since the last take (not typed into a text field)
  std::vector<std::string> dropped;   // files dropped on the window
  bool scale_changed = false;         // the content scale (DPI) changed
};

class Window {
 public:
  // Initialises GLFW, opens the window with a framebuffer of about width x height pixels and
  // loads GL. Throws oc::Error with GLFW's reason (no DISPLAY, no GL 3.3 core, ...).
  Window(int width, int height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  void framebuffer_size(int& width, int& height) const;  // pixels; 0 x 0 when minimised
  double framebuffer_scale() const;                      // framebuffer pixels per window unit (x)
  float content_scale() const;  // UI scale the system asks for (1 = 96 dpi)
  bool should_close() const;
  void request_close();
  // Processes events; waits up to timeout_s for one when timeout_s > 0.
  void process_events(double timeout_s);
  void swap_buffers();
  void set_title(const std::string& title);
  // Resizes the window so that its framebuffer is width x height pixels and waits (up to 1 s)
  // until the system reports that size.
  void resize_framebuffer(int width, int height);
  ViewportInput take_input();
  // Hands the key events since the last frame to Dear ImGui, one state change a key (a tap
  // within one frame is down for the next frame, up for the one after: KeyStateReplay); call it
  // right before ImGui's NewFrame.
  void feed_imgui_keys();

 private:
  static Window* self(GLFWwindow* w);
  static void on_mouse_button(GLFWwindow* w, int button, int action, int mods);
  static void on_cursor_pos(GLFWwindow* w, double x, double y);
  static void on_scroll(GLFWwindow* w, double dx, double dy);
  static void on_key(GLFWwindow* w, int key, int scancode, int action, int mods);
  static void on_char(GLFWwindow* w, unsigned int c);
  static void on_drop(GLFWwindow* w, int count, const char** paths);
  static void on_focus(GLFWwindow* w, int focused);
  static void on_cursor_enter(GLFWwindow* w, int entered);
  static void on_content_scale(GLFWwindow* w, float sx, float sy);

  GLFWwindow* window_ = nullptr;
  ViewportInput input_;
  KeyQueue keys_;
  KeyStateReplay imgui_keys_;
  bool read_keys_set_ = false;
  int drag_button_ = -1;  // GLFW button that started a viewport drag, -1 when none
  bool drag_pans_ = false;
  bool drag_light_ = false;  // a ctrl + left drag: it moves the light
  double last_x_ = 0, last_y_ = 0;
};

}  // namespace oc
