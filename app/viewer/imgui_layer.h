// Dear ImGui's context and its GLFW + OpenGL 3 backends, scaled for the window's content scale
// (the default font rasterised at 13 px times the scale, style sizes scaled). No imgui.ini is
// written (io.IniFilename = nullptr).
#pragma once

struct GLFWwindow;

namespace oc {

class ImGuiLayer {
 public:
  ImGuiLayer(GLFWwindow* window, float scale);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // Re-rasterises the font and rescales the style (the window moved to a screen of other DPI).
  void set_scale(float scale);
  float scale() const { return scale_; }
  void begin_frame();
  void end_frame();  // ImGui::Render(); draw with draw()
  void draw();       // the draw data of the last end_frame() into the bound framebuffer
  // Esc's first meaning: close an open popup (a colour picker, a combo box) or leave the text
  // field being edited. Returns whether there was one, so that Esc then does not quit.
  bool escape_closes_something();

 private:
  void apply_scale(float scale);
  float scale_ = 1.0f;
};

}  // namespace oc
