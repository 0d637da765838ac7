// The ImGui panel: octree, cloud, light, rendering, overlay, camera and screenshot controls.
// Widgets edit ViewSettings in place; the viewer compares the result with what it last applied,
// so only real changes reset accumulation.
#include "app/viewer/panel.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "app/job_fields.h"
#include "app/render_job.h"
#include "app/viewer/panel_file.h"
#include "app/viewer_core/colormap.h"
#include "app/viewer_core/light_colour.h"
#include "app/viewer_core/status_line.h"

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
    kGreen(0.5f, 0.9f, 0.5f, 1.0f), kYellow(1.0f, 0.85f, 0.35f, 1.0f);

// Widgets whose range, scale and tooltip are the field's row (render/scene_fields.h,
// app/job_fields.h): the panel and the scene file agree on what a value may be.
template <class S>
int slider_flags(const Field<S>& f) {
  return ImGuiSliderFlags_AlwaysClamp |
         ((f.flags & kFieldLogUi) ? ImGuiSliderFlags_Logarithmic : 0);
}
template <class S>
void row_tooltip(const Field<S>& f) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.help);
}
template <class S>
bool row_slider(const char* label, const Field<S>& f, float& v, const char* format) {
  const bool changed =
      ImGui::SliderFloat(label, &v, f.panel_lo(), f.panel_hi(), format, slider_flags(f));
  row_tooltip(f);
  return changed;
}
template <class S>
bool row_slider(const char* label, const Field<S>& f, uint32_t& v) {
  int x = int(std::min<uint32_t>(v, uint32_t(INT32_MAX)));
  const bool changed =
      ImGui::SliderInt(label, &x, int(f.panel_lo()), int(f.panel_hi()), "%d", slider_flags(f));
  if (changed) v = uint32_t(std::max(x, int(f.panel_lo())));
  row_tooltip(f);
  return changed;
}
template <class S>
bool row_drag3(const char* label, const Field<S>& f, Vec3& v, float speed) {
  const bool changed = ImGui::DragFloat3(label, &v.x, speed, f.panel_lo(), f.panel_hi(), "%.2f",
                                         ImGuiSliderFlags_AlwaysClamp);
  row_tooltip(f);
  return changed;
}

// An expensive build waits for the user (PanelInfo::confirm_build): a modal question with Build
// and Cancel; closing it otherwise (Esc) is Cancel.
void confirm_build_popup(const PanelInfo& info, PanelActions& a) {
  static bool asked = false;  // the popup was opened for the waiting build
  const char* id = "Build this octree?";
  if (info.confirm_build.empty()) {
    asked = false;
    return;
  }
  if (!ImGui::IsPopupOpen(id)) {
    if (asked) {  // closed without an answer
      a.build_declined = true;
      asked = false;
      return;
    }
    ImGui::OpenPopup(id);
    asked = true;
  }
  ImGui::SetNextWindowSize(ImVec2(24.0f * ImGui::GetFontSize(), 0.0f));
  if (ImGui::BeginPopupModal(id, nullptr, ImGuiWindowFlags_NoResize)) {
    ImGui::TextWrapped("%s", info.confirm_build.c_str());
    if (ImGui::Button("Build")) {
      a.build_confirmed = true;
      asked = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel (Esc)")) {
      a.build_declined = true;
      asked = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

void octree_section(ViewSettings& s, const PanelInfo& info, PanelActions& a) {
  if (!ImGui::CollapsingHeader("Octree", ImGuiTreeNodeFlags_DefaultOpen)) return;
  resolution_field(s, info, a);  // a decimal entry and slider (app/viewer/panel_file.cpp)
  if (!info.volume_model) {      // a mesh: the surface's leaves, or the solid's
    int fill = s.fill == Fill::Solid ? 1 : 0;
    if (ImGui::Combo("fill", &fill, "shell\0solid\0")) {
      s.fill = fill == 1 ? Fill::Solid : Fill::Shell;
      a.rebuild = true;
    }
  } else {  // a volume: every voxel is a leaf; how the density varies inside one
    int linear = s.volume.interpolation == Interpolation::Linear ? 1 : 0;
    if (ImGui::Combo("interpolation", &linear, "box\0linear\0")) {
      s.volume.interpolation = linear == 1 ? Interpolation::Linear : Interpolation::Box;
      a.rebuild = true;
    }
    row_tooltip(field_row(kBuildFields, "interpolation"));
  }
  if (info.building) {
    ImGui::ProgressBar(info.build_progress, ImVec2(-1.0f, 0.0f), info.build_stage.c_str());
  }
  if (!info.build_error.empty()) wrapped_colored(kRed, info.build_error);
  if (info.tree.present) {
    ImGui::Text("r %s  %s  depth %u", decimal_text(info.tree.resolution).c_str(),
                info.tree.volume ? enum_name(kInterpolationNames, info.tree.interpolation)
                                 : fill_name(info.tree.fill),
                info.tree.depth);
    ImGui::Text("%u nodes, %u leaves", info.tree.nodes, info.tree.leaves);
    ImGui::Text("%s, built in %.2f s", human_bytes(double(info.tree.bytes)).c_str(),
                info.tree.build_seconds);
  } else if (!info.building) {
    ImGui::TextDisabled("no octree");
  }
}

// The cloud's model: opacity per leaf (alpha) or the physical medium (docs/method.md,
// section 7). Every control is live; coverage density rebuilds the octree with coverage.
void medium_section(ViewSettings& s, PanelActions& a) {
  if (!ImGui::CollapsingHeader("Medium", ImGuiTreeNodeFlags_DefaultOpen)) return;
  Scene& sc = s.scene;
  int model = sc.model == CloudModel::Physical ? 1 : 0;
  if (ImGui::Combo("model", &model, "opacity (alpha)\0physical (sigma_t)\0")) {
    sc.model = model == 1 ? CloudModel::Physical : CloudModel::OpacityPerLeaf;
    if (needs_coverage(sc)) a.rebuild = true;
  }
  if (sc.model != CloudModel::Physical) return;
  row_slider("sigma_t", field_row(kSceneFields, "cloud.sigma_t"), sc.sigma_t, "%.4g /unit");
  ImGui::ColorEdit3("albedo", &sc.cloud_albedo.x, ImGuiColorEditFlags_Float);
  row_tooltip(field_row(kSceneFields, "cloud.albedo"));
  row_slider("g", field_row(kSceneFields, "cloud.g"), sc.g, "%.3f");
  row_slider("volume bounces", field_row(kSceneFields, "cloud.max_volume_bounces"),
             sc.max_volume_bounces);
  ImGui::ColorEdit3("emission", &sc.emission.x,
                    ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR);
  row_tooltip(field_row(kSceneFields, "cloud.emission"));
  int density = sc.density == Density::Coverage ? 1 : 0;
  if (ImGui::Combo("density", &density, "uniform\0coverage\0")) {
    sc.density = density == 1 ? Density::Coverage : Density::Uniform;
    if (needs_coverage(sc)) a.rebuild = true;
  }
  row_tooltip(field_row(kSceneFields, "cloud.density"));
}

void cloud_section(ViewSettings& s) {
  if (!ImGui::CollapsingHeader("Cloud", ImGuiTreeNodeFlags_DefaultOpen)) return;
  if (s.scene.model != CloudModel::Physical)
    row_slider("alpha", field_row(kSceneFields, "cloud.alpha"), s.scene.alpha, "%.3f");
  row_slider("threshold", field_row(kSceneFields, "cloud.threshold"), s.scene.threshold, "%.3f");
  if (s.scene.model == CloudModel::Physical) return;
  int est = s.scene.estimator == LightEstimator::LightCache ? 1 : 0;
  if (ImGui::Combo("lighting (L)", &est, "shadow rays\0light cache\0"))
    s.scene.estimator = est == 1 ? LightEstimator::LightCache : LightEstimator::ShadowRays;
  row_tooltip(field_row(kSceneFields, "cloud.estimator"));
}

void light_section(ViewSettings& s) {
  if (!ImGui::CollapsingHeader("Light")) return;
  row_drag3("position", field_row(kSceneFields, "light.position"), s.scene.light_position, 0.01f);
  ImGui::TextDisabled("or Ctrl + drag on the image");
  // The intensity as a colour and one strength number (app/viewer_core/light_colour.h).
  const Field<Scene>& f = field_row(kSceneFields, "light.intensity");
  LightColour lc = split_light(s.scene.light_intensity);
  bool changed = ImGui::ColorEdit3("colour", &lc.colour.x, ImGuiColorEditFlags_Float);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("the light's colour");
  changed |= ImGui::DragFloat("intensity", &lc.strength, std::max(0.01f, 0.01f * lc.strength),
                              f.panel_lo(), f.panel_hi(), "%.2f", ImGuiSliderFlags_AlwaysClamp);
  row_tooltip(f);
  if (changed) s.scene.light_intensity = join_light(lc);
  row_slider("radius", field_row(kSceneFields, "light.radius"), s.scene.light_radius, "%.3f");
}

void render_section(ViewSettings& s, const PanelInfo& info) {
  if (!ImGui::CollapsingHeader("Rendering", ImGuiTreeNodeFlags_DefaultOpen)) return;
  int target = int(s.target_spp);
  if (ImGui::InputInt("target spp", &target, 16, 256))
    s.target_spp = uint32_t(target < 1 ? 1 : target);
  if (ImGui::Button(s.paused ? "Resume (Space)" : "Pause (Space)")) s.paused = !s.paused;
  row_slider("exposure", field_row(kJobFields, "exposure"), s.exposure, "%.2f");
  // What the image shows: the path-traced image or an AOV of the primary ray (colour map).
  const std::vector<Aov> views = viewable_aovs(s.scene);
  int at = 0;
  for (size_t i = 0; i < views.size(); ++i)
    if (views[i] == s.aov) at = int(i);
  if (ImGui::BeginCombo("show (V)", enum_name(kAovNames, views[size_t(at)]))) {
    for (size_t i = 0; i < views.size(); ++i)
      if (ImGui::Selectable(enum_name(kAovNames, views[i]), int(i) == at)) s.aov = views[i];
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "count: leaves along the primary ray; transmittance: what passes the cloud; optical "
        "depth (physical medium): sigma_t times the length inside the leaves. Viridis colour "
        "map, the range in the status line's legend.");
  if (info.render_width != info.image_width || info.render_height != info.image_height)
    ImGui::TextColored(kGrey, "moving: %dx%d of %dx%d", info.render_width, info.render_height,
                       info.image_width, info.image_height);
  else
    ImGui::Text("%dx%d pixels", info.image_width, info.image_height);
  // "built in" only once no finer level is still being made (the status line's text then).
  if (s.scene.estimator == LightEstimator::LightCache) {
    if (!info.background_status.empty())
      ImGui::TextColored(kGrey, "%s (still running)", info.background_status.c_str());
    else if (info.light_cache_seconds > 0)
      ImGui::Text("light cache built in %.3f s", info.light_cache_seconds);
  }
}

void overlay_section(ViewSettings& s, const PanelInfo& info) {
  if (!ImGui::CollapsingHeader("Wireframe", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::Checkbox("octree boxes (W)", &s.wireframe);
  int levels = int(s.wire.levels);
  if (ImGui::Combo("levels", &levels, "readable (auto)\0leaves only\0all levels\0"))
    s.wire.levels = WireLevels(levels);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("readable: the finest level whose boxes are at least %.0f pixels wide",
                      kReadableBoxPixels);
  ImGui::Checkbox("fade with depth", &s.wire.depth_fade);
  ImGui::ColorEdit3("colour", s.wire.color, ImGuiColorEditFlags_NoInputs);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.6f);
  ImGui::SliderFloat("opacity", &s.wire.opacity, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  if (s.wireframe) {
    // What the boxes are, in leaves: the automatic level draws coarser cells when leaves would
    // be a wash of lines.
    if (info.wire_level < 0) {
      ImGui::Text("%zu boxes, every level", info.wire_boxes);
    } else if (uint32_t(info.wire_level) >= info.tree.depth) {
      ImGui::Text("showing the leaves (%zu boxes)", info.wire_boxes);
    } else {
      const uint32_t side = 1u << (info.tree.depth - uint32_t(info.wire_level));
      ImGui::TextWrapped("showing cells of %u x %u x %u leaves (%zu boxes, level %d of %u)%s", side,
                         side, side, info.wire_boxes, info.wire_level, info.tree.depth,
                         s.wire.levels == WireLevels::Readable ? "; zoom in for the leaves" : "");
    }
  }
  if (!info.wire_note.empty()) wrapped_colored(kGrey, info.wire_note);
}

void camera_section(ViewSettings& s, const PanelInfo& info, PanelActions& a) {
  if (!ImGui::CollapsingHeader("Camera")) return;
  camera_views(info.file, a.file);  // saved views and the turntable (app/viewer/panel_file.cpp)
  if (ImGui::Button("Reset (R)")) a.reset_camera = true;
  ImGui::SameLine();
  if (ImGui::Button("Frame model (F)")) a.frame_model = true;
  row_slider("fov", field_row(kCameraFields, "camera.fov_y_deg"), s.camera.fov_y_deg, "%.1f deg");
  const Camera& c = s.camera;
  ImGui::TextColored(kGrey, "eye    %.3f %.3f %.3f", c.eye.x, c.eye.y, c.eye.z);
  ImGui::TextColored(kGrey, "target %.3f %.3f %.3f", c.target.x, c.target.y, c.target.z);
}

}  // namespace

namespace {

ImVec2 to_imgui(double x, double y, double fb_scale) {
  return ImVec2(float(x / fb_scale), float(y / fb_scale));
}

void place_next_window(const PixelRect& r, double fb_scale) {
  ImGui::SetNextWindowPos(to_imgui(r.x, r.y, fb_scale), ImGuiCond_Always);
  ImGui::SetNextWindowSize(to_imgui(r.w, r.h, fb_scale), ImGuiCond_Always);
}

constexpr ImGuiWindowFlags kDocked = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                     ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoTitleBar |
                                     ImGuiWindowFlags_NoSavedSettings |
                                     ImGuiWindowFlags_NoBringToFrontOnFocus;

void backend_section(const PanelInfo& info) {
  if (!ImGui::CollapsingHeader("Backend and GL")) return;  // closed at start
  ImGui::Text("%s on %s", info.backend.c_str(), info.device.c_str());
  wrapped_colored(kGrey, "display: " + info.display_path);
  wrapped_colored(kGrey, "GL: " + info.gl_renderer);
  ImGui::Text("frame %.1f ms, render pass %.0f ms", info.ms_per_frame, info.pass_ms);
  ImGui::Text("window %dx%d, image %dx%d", info.fb_width, info.fb_height, info.image_width,
              info.image_height);
  if (!info.renderer_note.empty()) wrapped_colored(kGrey, info.renderer_note);
}

// The splitter between panel and image: drag it for the panel's width (double-click: default).
void splitter(ViewSettings& s, const PanelFrame& f) {
  if (f.layout.splitter.empty()) return;
  place_next_window(f.layout.splitter, f.fb_scale);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
  ImGui::SetNextWindowBgAlpha(1.0f);
  if (ImGui::Begin("##splitter", nullptr, kDocked | ImGuiWindowFlags_NoScrollbar)) {
    const ImVec2 size = ImGui::GetContentRegionAvail();
    ImGui::InvisibleButton("##drag", ImVec2(std::max(1.0f, size.x), std::max(1.0f, size.y)));
    const bool active = ImGui::IsItemActive();
    if (ImGui::IsItemHovered() || active) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
    // The panel's edge follows the mouse, keeping the offset at which it was grabbed (a cursor
    // that jumped onto the splitter in the same frame adds nothing).
    ImGuiStorage* storage = ImGui::GetStateStorage();
    const ImGuiID id = ImGui::GetID("##grab-offset");
    const float mouse_px = ImGui::GetIO().MousePos.x * float(f.fb_scale);
    if (ImGui::IsItemActivated()) storage->SetFloat(id, mouse_px - float(f.layout.panel.w));
    if (active) {
      const float panel_px = mouse_px - storage->GetFloat(id, 0.0f);
      s.layout.panel_width =
          dragged_panel_width(f.layout, f.fb_width, f.unit, double(panel_px - f.layout.panel.w));
    }
    if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
      s.layout.panel_width = LayoutChoice{}.panel_width;
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    ImGui::GetWindowDrawList()->AddRectFilled(
        lo, hi, ImGui::GetColorU32(active ? ImGuiCol_SeparatorActive : ImGuiCol_Separator));
  }
  ImGui::End();
  ImGui::PopStyleVar(2);
}

}  // namespace

PanelActions draw_panel(ViewSettings& s, const PanelInfo& info, const PanelFrame& f) {
  PanelActions a;
  if (f.layout.panel.empty()) return a;  // UI hidden (Tab), or a window too small for it
  place_next_window(f.layout.panel, f.fb_scale);
  ImGui::SetNextWindowBgAlpha(1.0f);
  if (s.layout.collapsed) {
    // The thin strip: one button to open the panel again.
    if (ImGui::Begin("##strip", nullptr, kDocked | ImGuiWindowFlags_NoScrollbar)) {
      if (ImGui::ArrowButton("##expand", ImGuiDir_Right)) s.layout.collapsed = false;
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("show the panel (Tab: all UI)");
    }
    ImGui::End();
    return a;
  }
  if (ImGui::Begin("octocloud", nullptr, kDocked)) {
    // Widgets take the width left of their labels (the longest, "volume bounces", fits), labels
    // at most 45% of a narrow panel.
    ImGui::PushItemWidth(
        -std::min(9.0f * ImGui::GetFontSize(), 0.45f * ImGui::GetContentRegionAvail().x));
    if (ImGui::ArrowButton("##collapse", ImGuiDir_Left)) s.layout.collapsed = true;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("collapse the panel to a strip");
    ImGui::SameLine();
    ImGui::TextColored(kGreen, "H: help   Tab: hide UI");
    // The sections scroll in a child above the messages' footer (always a child, so that the
    // sections' open state keeps its IDs whether a message shows or not).
    ImGui::BeginChild("##sections", ImVec2(0.0f, -f.footer), false);
    ImGui::TextWrapped("%s", info.model.c_str());
    if (!info.error.empty()) {
      wrapped_colored(kRed, info.error);
      if (ImGui::SmallButton("dismiss")) a.dismiss_error = true;
    }
    file_section(info.file, a.file);  // app/viewer/panel_file.cpp
    octree_section(s, info, a);
    medium_section(s, a);
    cloud_section(s);
    light_section(s);
    render_section(s, info);
    overlay_section(s, info);
    camera_section(s, info, a);
    if (ImGui::CollapsingHeader("Screenshot", ImGuiTreeNodeFlags_DefaultOpen)) {
      if (ImGui::Button("Save PNG (P)")) a.screenshot = true;
      ImGui::SameLine();
      ImGui::Checkbox("with panel", &s.screenshot_with_panel);
      if (!info.screenshot_message.empty())
        ImGui::TextWrapped("%s", info.screenshot_message.c_str());
    }
    backend_section(info);
    ImGui::EndChild();
    ImGui::PopItemWidth();
  }
  confirm_build_popup(info, a);
  ImGui::End();
  splitter(s, f);
  return a;
}

void draw_status_bar(const ViewSettings& s, const PanelInfo& info, const PanelFrame& f) {
  if (f.layout.status.empty()) return;
  place_next_window(f.layout.status, f.fb_scale);
  ImGui::SetNextWindowBgAlpha(1.0f);
  const float font = ImGui::GetFontSize();
  ImGui::PushStyleVar(
      ImGuiStyleVar_WindowPadding,
      ImVec2(0.4f * font, std::max(0.0f, 0.5f * (float(f.layout.status.h / f.fb_scale) - font))));
  if (ImGui::Begin("##status", nullptr,
                   kDocked | ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoInputs)) {
    if (info.aov_shown) {
      // The legend: the colour map from the range's low end (left) to its high end (right).
      const float bar_w = 8.0f * font, bar_h = 0.8f * font;
      const ImVec2 at = ImGui::GetCursorScreenPos();
      const ImVec2 lo(at.x, at.y + 0.5f * (font - bar_h));
      ImDrawList* dl = ImGui::GetWindowDrawList();
      constexpr int kSegments = 32;
      for (int k = 0; k < kSegments; ++k) {
        const Rgb8 c0 = viridis(float(k) / kSegments), c1 = viridis(float(k + 1) / kSegments);
        const ImU32 a0 = IM_COL32(c0.r, c0.g, c0.b, 255), a1 = IM_COL32(c1.r, c1.g, c1.b, 255);
        dl->AddRectFilledMultiColor(ImVec2(lo.x + bar_w * k / kSegments, lo.y),
                                    ImVec2(lo.x + bar_w * (k + 1) / kSegments, lo.y + bar_h), a0,
                                    a1, a1, a0);
      }
      ImGui::Dummy(ImVec2(bar_w, font));
      ImGui::SameLine();
      ImGui::TextUnformatted(legend_label(s.aov, info.aov_range).c_str());
      ImGui::SameLine();
      ImGui::TextColored(kGrey, "|");
      ImGui::SameLine();
    }
    // As much of the line as the bar holds (the least needed parts left out in a narrow window).
    const std::string line =
        fit_status_line(status_parts(info, s), ImGui::GetContentRegionAvail().x,
                        [](const std::string& t) { return ImGui::CalcTextSize(t.c_str()).x; });
    ImGui::TextUnformatted(line.c_str());
  }
  ImGui::End();
  ImGui::PopStyleVar();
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
        {"ctrl + left drag", "move the light around the target (Ctrl shows where it is)"},
        {"wheel", "dolly"},
        {"F", "frame the model in the image"},
        {"R", "reset the camera to the start view"},
        {"W", "octree wireframe on / off"},
        {"V", "show: beauty, count, transmittance, optical depth"},
        {"L", "lighting: shadow rays / light cache"},
        {"Tab", "hide / show all UI (the image fills the window)"},
        {"Space", "pause / resume"},
        {"P, F12",
         "screenshot (PNG, and PFM and EXR beside it; the image, or with the panel when ticked)"},
        {"Shift + P", "screenshot of the other kind (window / image)"},
        {"drag the panel's edge", "panel width (double-click: default)"},
        {"Ctrl+Z, Ctrl+Shift+Z", "undo, redo a settings change (cloud, light, resolution...)"},
        {"Ctrl+S", "save the scene file of what is shown"},
        {"Ctrl+C", "copy the `octocloud render` command for it"},
        {"1-4, Ctrl+1-4", "recall, save a camera view"},
        {"T", "turntable (auto-orbit) on / off"},
        {"F5", "reload the model"},
        {"H", "this help"},
        {"Esc", "close a popup or leave a field; else quit"},
        {"Ctrl+Q", "quit"},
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
