// The ImGui panel: octree, cloud, light, rendering, overlay, camera and screenshot controls.
// Widgets edit ViewSettings in place; the viewer compares the result with what it last applied,
// so only real changes reset accumulation.
#include "app/viewer/panel.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

namespace oc {

namespace {

std::string human_bytes(double b) {
  char s[64];
  if (b < 1024.0)
    std::snprintf(s, sizeof(s), "%.0f B", b);
  else if (b < 1048576.0)
    std::snprintf(s, sizeof(s), "%.1f KiB", b / 1024.0);
  else if (b < 1073741824.0)
    std::snprintf(s, sizeof(s), "%.1f MiB", b / 1048576.0);
  else
    std::snprintf(s, sizeof(s), "%.2f GiB", b / 1073741824.0);
  return s;
}

void wrapped_colored(const ImVec4& color, const std::string& text) {
  ImGui::PushStyleColor(ImGuiCol_Text, color);
  ImGui::TextWrapped("%s", text.c_str());
  ImGui::PopStyleColor();
}

const ImVec4 kRed(1.0f, 0.45f, 0.4f, 1.0f), kGrey(0.7f, 0.7f, 0.7f, 1.0f),
    kGreen(0.5f, 0.9f, 0.5f, 1.0f);

void octree_section(ViewSettings& s, const PanelInfo& info, PanelActions& a) {
  if (!ImGui::CollapsingHeader("Octree", ImGuiTreeNodeFlags_DefaultOpen)) return;
  float res = float(s.resolution);
  const float finest = float(info.finest_resolution);
  ImGui::SliderFloat("resolution", &res, finest < 1.0f ? finest : 0.999f, 1.0f, "%.4f",
                     ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp |
                         ImGuiSliderFlags_NoRoundToFormat);
  if (ImGui::IsItemEdited()) s.resolution = res;
  if (ImGui::IsItemDeactivatedAfterEdit()) a.rebuild = true;  // build once, on release
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "leaf edge in model units (largest side = 1); finest within the %.0f MiB budget: %.4g",
        info.max_octree_mb, info.finest_resolution);
  int fill = s.fill == Fill::Solid ? 1 : 0;
  if (ImGui::Combo("fill", &fill, "shell\0solid\0")) {
    s.fill = fill == 1 ? Fill::Solid : Fill::Shell;
    a.rebuild = true;
  }
  if (info.building) {
    ImGui::ProgressBar(info.build_progress, ImVec2(-1.0f, 0.0f), info.build_stage.c_str());
  }
  if (!info.build_error.empty()) wrapped_colored(kRed, info.build_error);
  if (info.tree.present) {
    ImGui::Text("r %.4g  %s  depth %u", info.tree.resolution, fill_name(info.tree.fill),
                info.tree.depth);
    ImGui::Text("%u nodes, %u leaves", info.tree.nodes, info.tree.leaves);
    ImGui::Text("%s, built in %.2f s", human_bytes(double(info.tree.bytes)).c_str(),
                info.tree.build_seconds);
  } else if (!info.building) {
    ImGui::TextDisabled("no octree");
  }
}

// The cloud's model: the report's (alpha per leaf) or the physical medium (docs/method.md,
// section 7). Every control is live; coverage density rebuilds the octree with coverage.
void medium_section(ViewSettings& s, PanelActions& a) {
  if (!ImGui::CollapsingHeader("Medium", ImGuiTreeNodeFlags_DefaultOpen)) return;
  Scene& sc = s.scene;
  int model = sc.model == CloudModel::Physical ? 1 : 0;
  if (ImGui::Combo("model", &model, "report (alpha per leaf)\0physical (extinction)\0")) {
    sc.model = model == 1 ? CloudModel::Physical : CloudModel::Report;
    if (needs_coverage(sc)) a.rebuild = true;
  }
  if (sc.model != CloudModel::Physical) return;
  ImGui::SliderFloat("sigma_t", &sc.sigma_t, 1e-3f, 1e4f, "%.4g /unit",
                     ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("extinction per world unit (the model's largest side is 1)");
  ImGui::ColorEdit3("albedo", &sc.cloud_albedo.x, ImGuiColorEditFlags_Float);
  ImGui::SliderFloat("g", &sc.g, -0.99f, 0.99f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Henyey-Greenstein anisotropy: > 0 forward, < 0 backward, 0 isotropic");
  int bounces = int(sc.max_volume_bounces);
  if (ImGui::SliderInt("volume bounces", &bounces, 1, 4096, "%d",
                       ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp))
    sc.max_volume_bounces = uint32_t(bounces < 1 ? 1 : bounces);
  int density = sc.density == Density::Coverage ? 1 : 0;
  if (ImGui::Combo("density", &density, "uniform\0coverage\0")) {
    sc.density = density == 1 ? Density::Coverage : Density::Uniform;
    if (needs_coverage(sc)) a.rebuild = true;
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("coverage: sigma_t times each leaf's fraction inside the solid");
}

void cloud_section(ViewSettings& s) {
  if (!ImGui::CollapsingHeader("Cloud", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (s.scene.model == CloudModel::Physical) {
    ImGui::SliderFloat("threshold", &s.scene.threshold, 0.0f, 0.99f, "%.3f",
                       ImGuiSliderFlags_AlwaysClamp);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("transmittance threshold of shadow rays (0 = off)");
    return;
  }
  ImGui::SliderFloat("alpha", &s.scene.alpha, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  ImGui::SliderFloat("threshold", &s.scene.threshold, 0.0f, 0.99f, "%.3f",
                     ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("transmittance threshold (0 = off)");
  int est = s.scene.estimator == LightEstimator::LightCache ? 1 : 0;
  if (ImGui::Combo("lighting", &est, "shadow rays\0light cache\0"))
    s.scene.estimator = est == 1 ? LightEstimator::LightCache : LightEstimator::ShadowRays;
}

void light_section(ViewSettings& s) {
  if (!ImGui::CollapsingHeader("Light")) return;
  ImGui::DragFloat3("position", &s.scene.light_position.x, 0.01f, -20.0f, 20.0f, "%.2f",
                    ImGuiSliderFlags_AlwaysClamp);
  ImGui::DragFloat3("intensity", &s.scene.light_intensity.x, 0.05f, 0.0f, 10000.0f, "%.2f",
                    ImGuiSliderFlags_AlwaysClamp);
  ImGui::SliderFloat("radius", &s.scene.light_radius, 0.0f, 2.0f, "%.3f",
                     ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
}

void render_section(ViewSettings& s, const PanelInfo& info) {
  if (!ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) return;
  int target = int(s.target_spp);
  if (ImGui::InputInt("target spp", &target, 16, 256))
    s.target_spp = uint32_t(target < 1 ? 1 : target);
  if (ImGui::Button(s.paused ? "Resume (Space)" : "Pause (Space)")) s.paused = !s.paused;
  ImGui::SliderFloat("exposure", &s.exposure, 0.05f, 20.0f, "%.2f",
                     ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  if (info.pass_running) ImGui::TextColored(kGrey, "rendering a pass...");
  if (info.render_width != info.fb_width || info.render_height != info.fb_height)
    ImGui::TextColored(kGrey, "moving: %dx%d of %dx%d", info.render_width, info.render_height,
                       info.fb_width, info.fb_height);
  else
    ImGui::Text("%dx%d pixels", info.fb_width, info.fb_height);
  if (s.scene.estimator == LightEstimator::LightCache && info.light_cache_seconds > 0)
    ImGui::Text("light cache built in %.3f s", info.light_cache_seconds);
}

void overlay_section(ViewSettings& s, const PanelInfo& info) {
  if (!ImGui::CollapsingHeader("Wireframe", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::Checkbox("octree boxes (W)", &s.wireframe);
  int levels = s.wire.all_levels ? 1 : 0;
  if (ImGui::Combo("levels", &levels, "leaves only\0all levels\0")) s.wire.all_levels = levels == 1;
  ImGui::ColorEdit3("colour", s.wire.color, ImGuiColorEditFlags_NoInputs);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
  ImGui::SliderFloat("opacity", &s.wire.opacity, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  if (s.wireframe) ImGui::Text("%zu boxes", info.wire_boxes);
  if (!info.wire_note.empty()) wrapped_colored(kGrey, info.wire_note);
}

void camera_section(ViewSettings& s, PanelActions& a) {
  if (!ImGui::CollapsingHeader("Camera")) return;
  if (ImGui::Button("Reset (R)")) a.reset_camera = true;
  ImGui::SameLine();
  if (ImGui::Button("Frame model (F)")) a.frame_model = true;
  ImGui::SliderFloat("fov", &s.camera.fov_y_deg, 5.0f, 120.0f, "%.1f deg",
                     ImGuiSliderFlags_AlwaysClamp);
  const Camera& c = s.camera;
  ImGui::TextColored(kGrey, "eye    %.3f %.3f %.3f", c.eye.x, c.eye.y, c.eye.z);
  ImGui::TextColored(kGrey, "target %.3f %.3f %.3f", c.target.x, c.target.y, c.target.z);
}

}  // namespace

PanelActions draw_panel(ViewSettings& s, const PanelInfo& info) {
  PanelActions a;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float pad = ImGui::GetStyle().WindowPadding.x;
  // Never taller than the window (tiny windows included: the limits stay positive).
  const float max_h = std::max(4.0f * ImGui::GetFontSize(), vp->WorkSize.y - 2.0f * pad);
  ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + pad, vp->WorkPos.y + pad), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 22.0f, max_h), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(std::max(max_h, vp->WorkSize.x), max_h));
  if (ImGui::Begin("octocloud")) {
    ImGui::TextWrapped("%s", info.model.c_str());
    ImGui::Text("%u / %u spp%s, %.2f M samples/s", info.spp_done, s.target_spp,
                s.paused ? " (paused)" : (info.spp_done >= s.target_spp ? " (done)" : ""),
                info.samples_per_second * 1e-6);
    ImGui::Text("frame %.1f ms, render pass %.0f ms", info.ms_per_frame, info.pass_ms);
    ImGui::Text("%s on %s", info.backend.c_str(), info.device.c_str());
    wrapped_colored(kGrey, "display: " + info.display_path);
    wrapped_colored(kGrey, "GL: " + info.gl_renderer);
    if (!info.renderer_note.empty()) wrapped_colored(kGrey, info.renderer_note);
    if (!info.error.empty()) {
      wrapped_colored(kRed, info.error);
      if (ImGui::SmallButton("dismiss")) a.dismiss_error = true;
    }
    octree_section(s, info, a);
    medium_section(s, a);
    cloud_section(s);
    light_section(s);
    render_section(s, info);
    overlay_section(s, info);
    camera_section(s, a);
    if (ImGui::CollapsingHeader("Screenshot", ImGuiTreeNodeFlags_DefaultOpen)) {
      if (ImGui::Button("Save PNG (P)")) a.screenshot = true;
      ImGui::SameLine();
      ImGui::Checkbox("with panel", &s.screenshot_with_panel);
      if (!info.screenshot_message.empty())
        ImGui::TextWrapped("%s", info.screenshot_message.c_str());
    }
    ImGui::TextColored(kGreen, "H: help");
  }
  ImGui::End();
  return a;
}

void draw_wait_overlay(const WaitStatus& status) {
  if (!status.active()) return;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const std::string text = status.text();
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  const float pad = 6.0f;
  const ImVec2 lo(vp->WorkPos.x + pad, vp->WorkPos.y + vp->WorkSize.y - size.y - 3.0f * pad);
  const ImVec2 hi(lo.x + size.x + 2.0f * pad, lo.y + size.y + 2.0f * pad);
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  dl->AddRectFilled(lo, hi, IM_COL32(0, 0, 0, 170), 3.0f);
  if (status.fraction >= 0.0f)
    dl->AddRectFilled(ImVec2(lo.x, hi.y - 3.0f),
                      ImVec2(lo.x + (hi.x - lo.x) * std::min(1.0f, status.fraction), hi.y),
                      IM_COL32(90, 170, 255, 230));
  dl->AddText(ImVec2(lo.x + pad, lo.y + pad), IM_COL32(255, 255, 255, 255), text.c_str());
}

void draw_help_overlay(bool& open) {
  if (!open) return;
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(
      ImVec2(vp->WorkPos.x + vp->WorkSize.x * 0.5f, vp->WorkPos.y + vp->WorkSize.y * 0.5f),
      ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.97f);
  if (ImGui::Begin("Help", &open,
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    static const char* const rows[][2] = {
        {"left drag", "orbit around the target"},
        {"right / middle drag, shift + left", "pan"},
        {"wheel", "dolly"},
        {"F", "frame the model"},
        {"R", "reset the camera to the start view"},
        {"W", "octree wireframe on / off"},
        {"Space", "pause / resume"},
        {"P, F12", "screenshot (PNG)"},
        {"H", "this help"},
        {"Esc", "quit"},
        {"drop a file", "load an OBJ or PLY model"},
    };
    if (ImGui::BeginTable("keys", 2)) {
      for (const auto& r : rows) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextColored(kGreen, "%s", r[0]);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(r[1]);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace oc
