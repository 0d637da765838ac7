#include "app/viewer/window.h"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE  // GL comes from glad
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <imgui.h>

#include <algorithm>

#include "base/check.h"

namespace oc {

namespace {

std::string g_glfw_error;  // last GLFW error, for the one-line message

void on_glfw_error(int code, const char* description) {
  g_glfw_error = std::string(description ? description : "unknown error") + " (GLFW error " +
                 std::to_string(code) + ")";
}

bool imgui_ready() {
  return ImGui::GetCurrentContext() != nullptr;
}

}  // namespace

Window::Window(int width, int height, const std::string& title) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw Error("cannot start GLFW: " + g_glfw_error);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_COCOA_RETINA_FRAMEBUFFER, GLFW_TRUE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = g_glfw_error;
    glfwTerminate();
    throw Error("cannot open a window with an OpenGL 3.3 core context: " + why);
  }
  glfwMakeContextCurrent(window_);
  if (!gladLoadGL(glfwGetProcAddress)) {
    glfwDestroyWindow(window_);
    glfwTerminate();
    throw Error("cannot load the OpenGL 3.3 core functions (glad)");
  }
  glfwSwapInterval(1);
  // High-DPI: make the framebuffer (what is rendered) about width x height pixels.
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  if (fw > 0 && fh > 0 && (fw != width || fh != height))
    glfwSetWindowSize(window_, std::max(1, width * width / fw), std::max(1, height * height / fh));

  glfwSetWindowUserPointer(window_, this);
  glfwSetMouseButtonCallback(window_, on_mouse_button);
  glfwSetCursorPosCallback(window_, on_cursor_pos);
  glfwSetScrollCallback(window_, on_scroll);
  glfwSetKeyCallback(window_, on_key);
  glfwSetCharCallback(window_, on_char);
  glfwSetDropCallback(window_, on_drop);
  glfwSetWindowFocusCallback(window_, on_focus);
  glfwSetCursorEnterCallback(window_, on_cursor_enter);
  glfwSetWindowContentScaleCallback(window_, on_content_scale);
  glfwGetCursorPos(window_, &last_x_, &last_y_);
}

Window::~Window() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void Window::framebuffer_size(int& width, int& height) const {
  // X11 reports the normal size for an iconified window: say 0 x 0 so that rendering pauses.
  if (glfwGetWindowAttrib(window_, GLFW_ICONIFIED)) {
    width = height = 0;
    return;
  }
  glfwGetFramebufferSize(window_, &width, &height);
}

double Window::framebuffer_scale() const {
  int ww = 0, wh = 0, fw = 0, fh = 0;
  glfwGetWindowSize(window_, &ww, &wh);
  glfwGetFramebufferSize(window_, &fw, &fh);
  return ww > 0 && fw > 0 ? double(fw) / double(ww) : 1.0;
}

float Window::content_scale() const {
  float sx = 1.0f, sy = 1.0f;
  glfwGetWindowContentScale(window_, &sx, &sy);
  return std::max(0.5f, std::max(sx, sy));
}

bool Window::should_close() const {
  return glfwWindowShouldClose(window_) != 0;
}
void Window::request_close() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}

void Window::process_events(double timeout_s) {
  if (timeout_s > 0.0)
    glfwWaitEventsTimeout(timeout_s);
  else
    glfwPollEvents();
}

void Window::swap_buffers() {
  glfwSwapBuffers(window_);
}
void Window::set_title(const std::string& title) {
  glfwSetWindowTitle(window_, title.c_str());
}

void Window::resize_framebuffer(int width, int height) {
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(window_, &fw, &fh);
  if (fw == width && fh == height) return;
  const double s = framebuffer_scale();
  glfwSetWindowSize(window_, std::max(1, int(width / s + 0.5)), std::max(1, int(height / s + 0.5)));
  const double t0 = glfwGetTime();
  while (glfwGetTime() - t0 < 1.0) {
    glfwWaitEventsTimeout(0.02);
    glfwGetFramebufferSize(window_, &fw, &fh);
    if (fw == width && fh == height) break;
  }
}

ViewportInput Window::take_input() {
  ViewportInput out = std::move(input_);
  input_ = ViewportInput{};
  out.ctrl_held = glfwGetKey(handle(), GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                  glfwGetKey(handle(), GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
  out.keys = keys_.take();
  return out;
}

Window* Window::self(GLFWwindow* w) {
  return static_cast<Window*>(glfwGetWindowUserPointer(w));
}

void Window::on_mouse_button(GLFWwindow* w, int button, int action, int mods) {
  if (imgui_ready()) ImGui_ImplGlfw_MouseButtonCallback(w, button, action, mods);
  Window* me = self(w);
  if (action == GLFW_PRESS && me->drag_button_ < 0) {
    // A drag belongs to the viewport only when it starts outside the panel; it then keeps the
    // mouse even when it crosses the panel.
    if (imgui_ready() && ImGui::GetIO().WantCaptureMouse) return;
    me->drag_button_ = button;
    me->drag_light_ = button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_CONTROL);
    me->drag_pans_ =
        !me->drag_light_ && (button != GLFW_MOUSE_BUTTON_LEFT || (mods & GLFW_MOD_SHIFT));
    glfwGetCursorPos(w, &me->last_x_, &me->last_y_);
  } else if (action == GLFW_RELEASE && button == me->drag_button_) {
    me->drag_button_ = -1;
  }
}

void Window::on_cursor_pos(GLFWwindow* w, double x, double y) {
  Window* me = self(w);
  if (me->drag_button_ >= 0) {
    const double dx = x - me->last_x_, dy = y - me->last_y_;
    if (me->drag_light_) {
      me->input_.light_dx += dx;
      me->input_.light_dy += dy;
    } else if (me->drag_pans_) {
      me->input_.pan_dx += dx;
      me->input_.pan_dy += dy;
    } else {
      me->input_.orbit_dx += dx;
      me->input_.orbit_dy += dy;
    }
  }
  me->last_x_ = x;
  me->last_y_ = y;
}

void Window::on_scroll(GLFWwindow* w, double dx, double dy) {
  if (imgui_ready()) {
    ImGui_ImplGlfw_ScrollCallback(w, dx, dy);
    if (ImGui::GetIO().WantCaptureMouse) return;
  }
  self(w)->input_.wheel += dy;
}

void Window::on_key(GLFWwindow* w, int key, int scancode, int action, int mods) {
  const KeyAction a = action == GLFW_PRESS    ? KeyAction::Press
                      : action == GLFW_REPEAT ? KeyAction::Repeat
                                              : KeyAction::Release;
  bool text_input = false;
  if (imgui_ready()) {
    // To ImGui at the next frame's start, one state change a key a frame (feed_imgui_keys).
    self(w)->imgui_keys_.push(KeyStateEvent{key, scancode, mods, a});
    text_input = ImGui::GetIO().WantTextInput;  // a text field has the keyboard
  }
  self(w)->keys_.push(key, a, mods, text_input);
}

void Window::feed_imgui_keys() {
  if (!imgui_ready()) return;
  if (!read_keys_set_) {  // the keys ImGui reads: its key map (set by the GLFW backend) and mods
    std::vector<int> keys{GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL, GLFW_KEY_LEFT_SHIFT,
                          GLFW_KEY_RIGHT_SHIFT,  GLFW_KEY_LEFT_ALT,      GLFW_KEY_RIGHT_ALT,
                          GLFW_KEY_LEFT_SUPER,   GLFW_KEY_RIGHT_SUPER};
    for (int k : ImGui::GetIO().KeyMap)
      if (k >= 0) keys.push_back(k);
    imgui_keys_.set_read_keys(std::move(keys));
    read_keys_set_ = true;
  }
  imgui_keys_.drain_for_frame([&](const KeyStateEvent& e) {
    const int action = e.action == KeyAction::Press    ? GLFW_PRESS
                       : e.action == KeyAction::Repeat ? GLFW_REPEAT
                                                       : GLFW_RELEASE;
    if (e.character != 0)
      ImGui_ImplGlfw_CharCallback(window_, e.character);
    else
      ImGui_ImplGlfw_KeyCallback(window_, e.key, e.scancode, action, e.mods);
  });
}

void Window::on_char(GLFWwindow* w, unsigned int c) {
  // In order with the keys (feed_imgui_keys).
  if (imgui_ready() && c != 0)
    self(w)->imgui_keys_.push(KeyStateEvent{0, 0, 0, KeyAction::Press, c});
}

void Window::on_drop(GLFWwindow* w, int count, const char** paths) {
  for (int i = 0; i < count; ++i) self(w)->input_.dropped.emplace_back(paths[i]);
}

void Window::on_focus(GLFWwindow* w, int focused) {
  if (imgui_ready()) ImGui_ImplGlfw_WindowFocusCallback(w, focused);
}

void Window::on_cursor_enter(GLFWwindow* w, int entered) {
  if (imgui_ready()) ImGui_ImplGlfw_CursorEnterCallback(w, entered);
}

void Window::on_content_scale(GLFWwindow* w, float, float) {
  self(w)->input_.scale_changed = true;
}

}  // namespace oc
