#include "app/viewer/imgui_layer.h"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_internal.h>  // ClosePopupToLevel, ClearActiveID (Debian's libimgui-dev)

#include <cmath>

#include "base/check.h"

namespace oc {

ImGuiLayer::ImGuiLayer(GLFWwindow* window, float scale) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini in the working folder
  io.LogFilename = nullptr;
  // Our window callbacks forward to the backend (app/viewer/window.cpp), hence false.
  if (!ImGui_ImplGlfw_InitForOpenGL(window, /*install_callbacks=*/false) ||
      !ImGui_ImplOpenGL3_Init("#version 330 core")) {
    ImGui::DestroyContext();
    throw Error("cannot initialise Dear ImGui's GLFW/OpenGL 3 backends");
  }
  apply_scale(scale);
}

ImGuiLayer::~ImGuiLayer() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

void ImGuiLayer::apply_scale(float scale) {
  scale_ = scale;
  ImGuiStyle& style = ImGui::GetStyle();
  style = ImGuiStyle();
  ImGui::StyleColorsDark(&style);
  style.WindowRounding = 4.0f;
  style.Colors[ImGuiCol_WindowBg].w = 0.88f;
  style.ScaleAllSizes(scale);
  // The docked parts (app/viewer/panel.cpp) are sized by the layout exactly: the status line and
  // the splitter are thinner than ImGui's default minimum of 32, which would cover the image.
  style.WindowMinSize = ImVec2(1.0f, 1.0f);
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  ImFontConfig font;
  font.SizePixels = std::round(13.0f * scale);
  io.Fonts->AddFontDefault(&font);
  io.FontGlobalScale = 1.0f;  // the font is rasterised at the scaled size instead
}

void ImGuiLayer::set_scale(float scale) {
  if (scale == scale_) return;
  ImGui_ImplOpenGL3_DestroyFontsTexture();
  apply_scale(scale);
  ImGui_ImplOpenGL3_CreateFontsTexture();
}

void ImGuiLayer::begin_frame() {
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void ImGuiLayer::end_frame() {
  ImGui::Render();
}

void ImGuiLayer::draw() {
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

bool ImGuiLayer::escape_closes_something() {
  ImGuiContext* g = ImGui::GetCurrentContext();
  if (!g) return false;
  bool closed = false;
  if (g->OpenPopupStack.Size > 0) {
    ImGui::ClosePopupToLevel(0, true);
    closed = true;
  }
  if (g->ActiveId != 0) {  // a text field (or a drag) in progress: cancel it
    ImGui::ClearActiveID();
    closed = true;
  }
  return closed;
}

}  // namespace oc
