// `octocloud view`: window set-up, the frame loop, drawing and screenshots.
#include "app/viewer/viewer.h"

#include <imgui.h>

#include <filesystem>
#include <iostream>

#include "app/viewer/gl_check.h"
#include "app/viewer/panel.h"
#include "app/viewer/read_back.h"
#include "app/viewer/viewer_app.h"
#include "app/viewer_core/screenshot.h"
#include "base/check.h"

namespace oc {

int run_viewer(const RenderJob& job, const ViewFlags& flags) {
  std::unique_ptr<Window> window;
  try {
    window = std::make_unique<Window>(
        job.frame.width, job.frame.height,
        "octocloud - " + std::filesystem::path(job.model).filename().string());
  } catch (const Error& e) {
    std::cerr << "octocloud: " << e.what()
              << "; the viewer needs a display; for headless rendering use `octocloud render --out "
                 "FILE.png`\n";
    return 1;
  }
  ViewerApp app(job, flags, *window);
  return app.run();
}

ViewerApp::ViewerApp(const RenderJob& job, const ViewFlags& flags, Window& window)
    : job_(job),
      flags_(flags),
      window_(window),
      imgui_(window.handle(), window.content_scale()),
      render_(job, /*synchronous=*/flags.frames > 0),
      model_(job.model, job.build.max_octree_mb, job.max_memory_mb) {
  settings_.scene = job.scene;
  settings_.camera = job.camera;
  settings_.exposure = job.exposure;
  settings_.target_spp = job.spp;
  settings_.resolution = job.build.resolution;
  settings_.fill = job.build.fill;
  settings_.screenshot_with_panel = flags.with_panel;
  model_.load(job.model, settings_);
}

int ViewerApp::run() {
  const Clock::time_point t0 = Clock::now();
  while (!window_.should_close()) frame();
  if (flags_.frames > 0) {
    // Automation: one line of figures on stderr (stdout carries only screenshot paths).
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::cerr << "octocloud view: " << frames_counted_ << " frames in " << s << " s, "
              << render_.samples_done() << " spp; " << rendering_frames_ << " rendering frames, "
              << (rendering_frames_ ? rendering_ms_sum_ / double(rendering_frames_) : 0.0)
              << " ms each, " << render_.samples_per_second() * 1e-6 << " M samples/s\n";
  }
  return exit_code_;
}

void ViewerApp::frame() {
  // Wait for events only when there is nothing to render (no busy loop at the target spp). While
  // a pass runs on the worker, wait about a 60 Hz frame; the worker's end of pass wakes us early.
  window_.process_events(render_.event_wait(
      settings_, shot_.pending, model_.building() || render_.making_light_cache() ? 0.03 : 0.05));
  const Clock::time_point t0 = Clock::now();
  rendered_this_frame_ = false;

  ViewportInput input = window_.take_input();
  if (input.scale_changed) imgui_.set_scale(window_.content_scale());
  int fw = 0, fh = 0;
  window_.framebuffer_size(fw, fh);
  bool continuous = false;
  try {
    handle_input(input, fw, fh, continuous);
  } catch (const std::exception& e) {
    error_ = e.what();
  }

  // A frame counts towards --frames once the start model is shown (or failed to load).
  const bool counts = !model_.start_pending();
  const bool last = window_.should_close() ||
                    (flags_.frames > 0 && counts && frames_counted_ + 1 >= flags_.frames);
  if (last && !flags_.screenshot.empty())
    shot_ = ScreenshotRequest{true, flags_.with_panel, flags_.screenshot, true};

  if (fw <= 0 || fh <= 0) {
    // Minimised: nothing to draw into; render nothing, keep the state, wait for a restore.
    if (last && shot_.on_exit) {
      std::cerr << "octocloud: " << shot_.path << ": not written (the window was minimised)\n";
      exit_code_ = 1;
    }
    if (counts) ++frames_counted_;
    if (last) window_.request_close();
    window_.process_events(0.1);
    return;
  }

  imgui_.begin_frame();
  const PanelActions actions = draw_panel(settings_, panel_info(fw, fh));
  draw_help_overlay(settings_.show_help);
  draw_wait_overlay(wait_status());
  const bool ui_dragging = ImGui::IsAnyItemActive();
  imgui_.end_frame();

  try {
    handle_actions(actions, fw, fh);
    poll_model();
    rendered_this_frame_ = render_.update(settings_, fw, fh, continuous || ui_dragging);
    if (std::string e = render_.take_octree_error(); !e.empty()) error_ = e;  // rendering goes on
  } catch (const std::exception& e) {
    // Shown in the panel; pausing stops the same error from repeating every frame.
    error_ = std::string(e.what()) + " (rendering paused)";
    settings_.paused = true;
  }
  try {
    draw(fw, fh);
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  window_.swap_buffers();

  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  frame_ms_ = frame_ms_ > 0.0 ? 0.8 * frame_ms_ + 0.2 * ms : ms;
  if (rendered_this_frame_) {
    ++rendering_frames_;
    rendering_ms_sum_ += ms;
  }
  if (counts) ++frames_counted_;
  if (last) {
    if (flags_.frames > 0 && !model_.start_error().empty())
      exit_code_ = 1;  // automation: the model never showed
    window_.request_close();
  }
}

void ViewerApp::poll_model() {
  // A new octree goes to the render side (shown from its next pass); the overlay and the title
  // follow the model side.
  const ViewerModel::Change c = model_.poll(settings_, render_);
  if (c == ViewerModel::Change::Octree || c == ViewerModel::Change::Model)
    wireframe_.upload(*model_.wire());
  if (c == ViewerModel::Change::Model)
    window_.set_title("octocloud - " +
                      std::filesystem::path(model_.model_path()).filename().string());
}

void ViewerApp::draw(int fw, int fh) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fw, fh);
  glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
  GL_CHECK(glClear(GL_COLOR_BUFFER_BIT));
  render_.draw_image(fw, fh);
  // The overlay uses the camera the image was rendered with, at the full framebuffer size.
  if (settings_.wireframe && model_.has_octree())
    wireframe_.draw(render_.shown_camera(settings_.camera), fw, fh, settings_.wire);
  if (shot_.pending && !shot_.with_panel) capture(shot_, fw, fh);
  imgui_.draw();
  if (shot_.pending && shot_.with_panel) capture(shot_, fw, fh);
}

void ViewerApp::capture(const ScreenshotRequest& request, int fw, int fh) {
  shot_.pending = false;
  std::string path = request.path;
  try {
    if (path.empty())
      path = unique_screenshot_path(
          flags_.screenshot_dir,
          screenshot_file_name(std::time(nullptr), render_.shown_spp(),
                               render_.shown_with_shadow_rays() ? "shadow-rays" : ""));
    const std::vector<uint8_t> rgba = read_back_buffer(fw, fh);
    save_screenshot(path, rgba, fw, fh);
    screenshot_message_ = "saved " + path;
    std::cout << path << std::endl;
  } catch (const std::exception& e) {
    screenshot_message_ = e.what();
    if (request.on_exit) {
      std::cerr << "octocloud: " << e.what() << "\n";
      exit_code_ = 1;
    }
  }
}

WaitStatus ViewerApp::wait_status() const {
  return combine(model_.wait_status(), render_.wait_status());
}

PanelInfo ViewerApp::panel_info(int fw, int fh) const {
  PanelInfo p;
  render_.fill_panel(p, fw, fh);
  model_.fill_panel(p, settings_);
  p.rendering = rendered_this_frame_;
  p.fb_width = fw;
  p.fb_height = fh;
  p.ms_per_frame = frame_ms_;
  p.screenshot_message = screenshot_message_;
  p.error = error_;
  return p;
}

}  // namespace oc
