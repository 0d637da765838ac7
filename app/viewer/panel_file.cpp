#include "app/viewer/panel_file.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "app/render_job.h"
#include "base/check.h"

namespace oc {

namespace {
const ImVec4 kGreyText(0.7f, 0.7f, 0.7f, 1.0f), kRedText(1.0f, 0.45f, 0.4f, 1.0f);
}  // namespace

void file_section(const FileInfo& info, FileActions& a) {
  static char path[4096] = "";
  // A model failed and none is shown: open the section once, with the failed path in the field
  // and the keyboard in it, so the first thing a user can do is fix the path.
  static std::string offered;  // the failed path last offered (offered once)
  const bool offer = !info.failed_model.empty() && info.failed_model != offered;
  if (offer) {
    offered = info.failed_model;
    std::snprintf(path, sizeof path, "%s", info.failed_model.c_str());
    ImGui::SetNextItemOpen(true, ImGuiCond_Always);
  }
  if (info.failed_model.empty()) offered.clear();
  if (!ImGui::CollapsingHeader("File")) return;
  if (!info.failed_model.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRedText);
    ImGui::TextWrapped(
        "No model is shown. Type a model's path and press Enter, or drop a file on "
        "the window.");
    ImGui::PopStyleColor();
  }
  if (offer) ImGui::SetKeyboardFocusHere();
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.7f);
  const bool enter =
      ImGui::InputTextWithHint("##open", "model path (.obj, .ply, .ply.gz, .vdb, .nvdb)", path,
                               sizeof path, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if ((ImGui::Button("Open") || enter) && path[0] != '\0') a.open_path = path;
  if (ImGui::Button("Reload (F5)")) a.reload = true;
  if (!info.recent.empty() && ImGui::TreeNode("Recent models")) {
    for (const std::string& r : info.recent) {
      // The name and its folder's, so that two bunny.obj can be told apart; the whole path in
      // the tooltip.
      const std::filesystem::path fp(r);
      const std::string folder = fp.parent_path().filename().string();
      const std::string label = fp.filename().string() +
                                (folder.empty() ? std::string() : "  (" + folder + "/)") + "##" + r;
      if (ImGui::Selectable(label.c_str())) a.open_path = r;
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", r.c_str());
    }
    ImGui::TreePop();
  }
  if (ImGui::Button("Save scene (Ctrl+S)")) a.save_scene = true;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "a scene file of exactly what is shown: `octocloud render --scene FILE` renders the same "
        "image at the same spp and seed");
  // Its own line: beside Save scene the label was cut at the panel's default width.
  if (ImGui::Button("Copy command (Ctrl+C)")) a.copy_command = true;
  if (!info.last_scene.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kGreyText);
    ImGui::TextWrapped("%s", info.last_scene.c_str());
    ImGui::PopStyleColor();
  }
}

// The Camera section's saved views (keys 1-4, Ctrl+1-4) and the turntable (T).
void camera_views(const FileInfo& info, FileActions& a) {
  ImGui::TextUnformatted("views");
  for (int k = 0; k < CameraBookmarks::kSlots; ++k) {
    ImGui::SameLine();
    char label[32];
    std::snprintf(label, sizeof label, "%d##recall", k + 1);
    ImGui::BeginDisabled(!info.bookmarks[size_t(k)]);
    if (ImGui::SmallButton(label)) a.recall_bookmark = k;
    ImGui::EndDisabled();
  }
  ImGui::SameLine();
  ImGui::TextDisabled("(keys 1-4)");
  ImGui::TextUnformatted("save ");
  for (int k = 0; k < CameraBookmarks::kSlots; ++k) {
    ImGui::SameLine();
    char label[32];
    std::snprintf(label, sizeof label, "%d##save", k + 1);
    if (ImGui::SmallButton(label)) a.save_bookmark = k;
  }
  ImGui::SameLine();
  ImGui::TextDisabled("(Ctrl+1-4)");
  bool on = info.turntable;
  if (ImGui::Checkbox("turntable (T)", &on)) a.toggle_turntable = true;
  ImGui::SameLine();
  float speed = info.turntable_deg_per_s;
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x);
  if (ImGui::SliderFloat("##speed", &speed, 1.0f, 180.0f, "%.0f deg/s",
                         ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_Logarithmic))
    a.turntable_deg_per_s = speed;
}

void resolution_field(ViewSettings& s, const PanelInfo& info, PanelActions& a) {
  // The entry's text follows the value while it is not being edited (a finished build, the
  // slider); what is typed stays until Enter or leaving the entry.
  static char text[64] = "";
  static double shown = std::nan("");
  static std::string problem;
  static bool editing = false;  // the entry was active last frame
  if (!editing && !(shown == s.resolution)) {
    std::snprintf(text, sizeof text, "%s", decimal_text(s.resolution).c_str());
    shown = s.resolution;
  }
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.35f);
  ImGui::InputText("##res", text, sizeof text,
                   ImGuiInputTextFlags_CharsScientific | ImGuiInputTextFlags_AutoSelectAll);
  editing = ImGui::IsItemActive();
  const bool commit = ImGui::IsItemDeactivatedAfterEdit();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "leaf edge in model units (largest side = 1), read as --res reads it; finest within the "
        "%.0f MiB budget: %s",
        info.max_octree_mb, decimal_text(info.finest_resolution).c_str());
  if (commit) {
    try {
      const double v = parse_decimal("resolution", text);
      if (!(v > 0.0) || !std::isfinite(v))
        throw Error("resolution must be a positive number, got '" + std::string(text) + "'");
      problem.clear();
      s.resolution = v;
      shown = v;
      a.rebuild = true;
    } catch (const Error& e) {
      problem = e.what();
      shown = std::nan("");  // show the value again
    }
  }
  ImGui::SameLine();
  // The slider: 3 significant digits, so that what it sets is a short decimal.
  float r = float(s.resolution);
  const float finest = float(info.finest_resolution);
  // What is left after the label, so that "resolution" is never cut at any panel width.
  const ImGuiStyle& style = ImGui::GetStyle();
  ImGui::SetNextItemWidth(std::max(ImGui::GetFontSize() * 2.0f,
                                   ImGui::GetContentRegionAvail().x -
                                       ImGui::CalcTextSize("resolution").x -
                                       style.ItemInnerSpacing.x - style.ScrollbarSize * 0.5f));
  if (ImGui::SliderFloat("resolution", &r, finest < 1.0f ? finest : 0.999f, 1.0f, "",
                         ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp |
                             ImGuiSliderFlags_NoRoundToFormat)) {
    s.resolution = round_to_digits(double(r), 3);
  }
  if (ImGui::IsItemDeactivatedAfterEdit()) a.rebuild = true;  // build once, on release
  if (!problem.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRedText);
    ImGui::TextWrapped("%s", problem.c_str());
    ImGui::PopStyleColor();
  }
}

}  // namespace oc
