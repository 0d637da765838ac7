#include "app/viewer/viewer_handoff.h"

#define GLFW_INCLUDE_NONE  // GL comes from glad
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "app/atomic_file.h"
#include "app/image_io.h"
#include "app/turntable.h"
#include "app/viewer_core/scene_snapshot.h"

namespace oc {

ViewerHandoff::ViewerHandoff(const ViewFlags& flags, ViewSettings& settings, ViewerModel& model,
                             ViewerRender& render, Window& window)
    : flags_(flags),
      settings_(settings),
      model_(model),
      render_(render),
      window_(window),
      recent_(RecentModels::default_file()) {}

bool ViewerHandoff::handle_key(int key, int mods, int fw, int fh) {
  const bool ctrl = (mods & GLFW_MOD_CONTROL) != 0;
  if (key >= GLFW_KEY_1 && key < GLFW_KEY_1 + CameraBookmarks::kSlots) {
    if (ctrl)
      save_bookmark(key - GLFW_KEY_1);
    else
      recall_bookmark(key - GLFW_KEY_1);
    return true;
  }
  if (ctrl && key == GLFW_KEY_S) {
    save_scene(fw, fh);
    return true;
  }
  if (ctrl && key == GLFW_KEY_C) {
    copy_command(fw, fh);
    return true;
  }
  if (!ctrl && key == GLFW_KEY_T) {
    toggle_turntable();
    return true;
  }
  if (key == GLFW_KEY_F5) {
    reload_model();
    return true;
  }
  return false;
}

void ViewerHandoff::apply(const FileActions& a, int fw, int fh) {
  if (!a.open_path.empty()) open_model(a.open_path);
  if (a.reload) reload_model();
  if (a.save_scene) save_scene(fw, fh);
  if (a.copy_command) copy_command(fw, fh);
  if (a.toggle_turntable) toggle_turntable();
  if (a.turntable_deg_per_s > 0.0f) turntable_deg_per_s_ = a.turntable_deg_per_s;
  if (a.save_bookmark >= 0) save_bookmark(a.save_bookmark);
  if (a.recall_bookmark >= 0) recall_bookmark(a.recall_bookmark);
}

ShownView ViewerHandoff::shown_view(int fw, int fh) const {
  PanelInfo p;
  model_.fill_panel(p, settings_);
  ShownView v;
  v.model = model_.model_path();
  v.resolution = p.tree.present ? p.tree.resolution : settings_.resolution;
  v.fill = p.tree.present ? p.tree.fill : settings_.fill;
  v.volume = settings_.volume;
  if (p.tree.present && p.tree.volume) v.volume.interpolation = p.tree.interpolation;
  v.scene = settings_.scene;
  v.camera = render_.shown_camera(settings_.camera);
  v.frame = render_.frame_settings();
  v.frame.width = fw;
  v.frame.height = fh;
  v.spp = settings_.target_spp;
  v.exposure = settings_.exposure;
  return v;
}

std::string ViewerHandoff::save_scene(int fw, int fh) {
  if (fw <= 0 || fh <= 0) return "";
  try {
    const RenderJob job = shown_job(shown_view(fw, fh));
    const std::string path = save_scene_file(flags_.screenshot_dir, job, std::time(nullptr));
    last_scene_ = path;
    std::cout << path << std::endl;
    toasts_.info("scene saved: " + path + " (octocloud render --scene it: the same image)");
    return path;
  } catch (const std::exception& e) {
    std::cerr << "octocloud: save scene: " << e.what() << "\n";
    toasts_.error(std::string("scene not saved: ") + e.what());
    return "";
  }
}

void ViewerHandoff::save_recovery_scene(int fw, int fh, double seconds) {
  const std::string path = recovery_scene_path();
  if (path.empty() || fw <= 0 || fh <= 0) return;
  try {
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
    const std::string text = scene_json(shown_job(shown_view(fw, fh)));
    write_file_atomic(path, text.data(), text.size());
    std::fprintf(stderr,
                 "octocloud: quit with %.0f s of samples on screen; the view is saved in %s "
                 "(octocloud view --scene %s brings it back, render --scene renders it)\n",
                 seconds, path.c_str(), path.c_str());
  } catch (const std::exception& e) {
    std::cerr << "octocloud: the recovery scene was not saved: " << e.what() << "\n";
  }
}

void ViewerHandoff::copy_command(int fw, int fh) {
  const std::string scene = save_scene(fw, fh);
  if (scene.empty()) return;  // save_scene said why
  try {
    RenderJob job;
    load_scene_file(scene, job);  // the spp as written
    // render-<scene name>.png beside the scene: not taken for one of the viewer's screenshots.
    const std::filesystem::path sp(scene);
    const std::string out = (sp.parent_path() / ("render-" + sp.stem().string() + ".png")).string();
    last_command_ = reproduce_command(scene, job, out);
  } catch (const std::exception& e) {  // the file just written no longer reads (removed, edited)
    std::cerr << "octocloud: copy command: " << e.what() << "\n";
    toasts_.error(std::string("command not copied: ") + e.what());
    return;
  }
  glfwSetClipboardString(window_.handle(), last_command_.c_str());
  std::cout << last_command_ << std::endl;
  toasts_.info("copied to the clipboard: " + last_command_);
}

void ViewerHandoff::open_model(const std::string& path) {
  toasts_.info("loading " + path);
  model_.load(path, settings_);
}

void ViewerHandoff::reload_model() {
  const std::string path = model_.model_path();
  if (path.empty()) {
    toasts_.error("no model to reload");
    return;
  }
  toasts_.info("reloading " + path);
  model_.load(path, settings_);
}

void ViewerHandoff::save_bookmark(int slot) {
  bookmarks_.save(slot, settings_.camera);
  toasts_.info("view " + std::to_string(slot + 1) + " saved (key " + std::to_string(slot + 1) +
               " recalls it)");
}

void ViewerHandoff::recall_bookmark(int slot) {
  if (const std::optional<Camera> c = bookmarks_.recall(slot)) {
    settings_.camera = *c;
    turntable_ = false;  // a recalled view stays put
  } else {
    toasts_.info("no view " + std::to_string(slot + 1) + " yet (Ctrl+" + std::to_string(slot + 1) +
                 " saves the current one)");
  }
}

void ViewerHandoff::toggle_turntable() {
  turntable_ = !turntable_;
  last_advance_ = Clock::now();
}

void ViewerHandoff::advance(bool& continuous) {
  if (!turntable_) return;
  const Clock::time_point now = Clock::now();
  // A slow frame turns by at most 0.1 s worth: the orbit never jumps.
  const double dt = std::min(0.1, std::chrono::duration<double>(now - last_advance_).count());
  last_advance_ = now;
  if (dt <= 0.0) return;
  settings_.camera =
      turntable_camera(settings_.camera, double(turntable_deg_per_s_) * M_PI / 180.0 * dt);
  continuous = true;
}

void ViewerHandoff::on_model_change(ViewerModel::Change c) {
  const bool first = std::exchange(first_result_, false);
  if (c == ViewerModel::Change::Refused) {
    PanelInfo p;
    model_.fill_panel(p, settings_);
    if (!first) std::cerr << "octocloud: " << p.build_error << "\n";  // the start one is printed
    toasts_.error(p.build_error);
  } else if (c == ViewerModel::Change::Model) {
    toasts_.dismiss_errors();
    if (!first) toasts_.info("loaded " + model_.model_path());
    const std::string note = recent_.add(model_.model_path());
    if (!note.empty()) std::cerr << "octocloud: " << note << "\n";
  } else if (c == ViewerModel::Change::Octree) {
    toasts_.dismiss_errors();
  }
}

void ViewerHandoff::after_screenshot(const std::string& png_path) {
  std::vector<float> rgb;
  int w = 0, h = 0;
  uint32_t spp = 0;
  std::string written = png_path;
  try {
    if (render_.read_linear(rgb, w, h, spp)) {
      std::filesystem::path p(png_path);
      const std::string pfm = p.replace_extension(".pfm").string();
      write_pfm(pfm, rgb, w, h);
      std::cout << pfm << std::endl;
      written += ", .pfm";
      if (have_openexr()) {
        const std::string exr = p.replace_extension(".exr").string();
        write_exr(exr, rgb, w, h);
        std::cout << exr << std::endl;
        written += ", .exr";
      } else {
        written += " (no .exr: this build has no OpenEXR)";
      }
    } else {
      written += " (no linear image: no samples yet)";
    }
    toasts_.info("saved " + written);
  } catch (const std::exception& e) {
    std::cerr << "octocloud: " << e.what() << "\n";
    toasts_.error(std::string("saved ") + png_path + ", but the linear image failed: " + e.what());
  }
}

void ViewerHandoff::fill(FileInfo& f) const {
  f.recent = recent_.paths();
  for (int k = 0; k < CameraBookmarks::kSlots; ++k) f.bookmarks[size_t(k)] = bookmarks_.has(k);
  f.turntable = turntable_;
  f.turntable_deg_per_s = turntable_deg_per_s_;
  f.last_scene = last_scene_;
  f.last_command = last_command_;
}

namespace {
// The toasts' box: at the docked panel's foot, inside it, when it is open; else over the image's
// foot. In window units.
struct ToastBox {
  float x, bottom, width, height;
};
ToastBox toast_box(const PixelRect& panel, bool panel_open, const PixelRect& image,
                   double fb_scale) {
  const float s = float(fb_scale > 0.0 ? fb_scale : 1.0);
  const PixelRect& r = panel_open && !panel.empty() ? panel : image;
  if (r.empty()) {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    return ToastBox{vp->WorkPos.x, vp->WorkPos.y + vp->WorkSize.y, vp->WorkSize.x, vp->WorkSize.y};
  }
  return ToastBox{float(r.x) / s, float(r.y + r.h) / s, float(r.w) / s, float(r.h) / s};
}
}  // namespace

float ViewerHandoff::toast_footer(const PixelRect& panel, double fb_scale) {
  const auto& shown = toasts_.shown();
  if (shown.empty() || panel.empty()) return 0.0f;
  const ImGuiStyle& st = ImGui::GetStyle();
  const float pad = ImGui::GetFontSize() * 0.5f;
  const ToastBox b = toast_box(panel, true, panel, fb_scale);
  const float wrap = std::max(1.0f, b.width - 2.0f * pad - 2.0f * st.WindowPadding.x);
  float h = 2.0f * st.WindowPadding.y + 2.0f * pad;
  bool any_error = false;
  for (const Toasts::Toast& t : shown) {
    h += ImGui::CalcTextSize(t.text.c_str(), nullptr, false, wrap).y + st.ItemSpacing.y;
    any_error = any_error || t.error;
  }
  if (any_error) h += ImGui::GetFrameHeight() + st.ItemSpacing.y;  // "dismiss"
  return std::min(h, 0.5f * b.height);
}

void ViewerHandoff::draw_toasts(const PixelRect& panel, bool panel_open, const PixelRect& image,
                                double fb_scale) {
  const auto& shown = toasts_.shown();
  if (shown.empty()) return;
  const float pad = ImGui::GetFontSize() * 0.5f;
  const ToastBox b = toast_box(panel, panel_open, image, fb_scale);
  const float w = std::max(1.0f, b.width - 2.0f * pad);
  ImGui::SetNextWindowPos(ImVec2(b.x + pad, b.bottom - pad), ImGuiCond_Always, ImVec2(0.0f, 1.0f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0),
                                      ImVec2(w, std::max(1.0f, b.height - 2.0f * pad)));
  const float wrap = std::max(1.0f, w - 2.0f * ImGui::GetStyle().WindowPadding.x);
  ImGui::SetNextWindowBgAlpha(0.85f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                 ImGuiWindowFlags_NoSavedSettings;
  if (ImGui::Begin("##toasts", nullptr, flags)) {
    ImGui::PushTextWrapPos(wrap);
    bool any_error = false;
    for (const Toasts::Toast& t : shown) {
      ImGui::PushStyleColor(ImGuiCol_Text, t.error ? ImVec4(1.0f, 0.45f, 0.4f, 1.0f)
                                                   : ImVec4(0.85f, 0.95f, 0.85f, 1.0f));
      ImGui::TextWrapped("%s", t.text.c_str());
      ImGui::PopStyleColor();
      any_error = any_error || t.error;
    }
    ImGui::PopTextWrapPos();
    if (any_error && ImGui::SmallButton("dismiss")) toasts_.dismiss_errors();
  }
  ImGui::End();
}

}  // namespace oc
