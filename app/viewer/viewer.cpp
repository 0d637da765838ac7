// `octocloud view`: window set-up, the frame loop, drawing and screenshots.
#include "app/viewer/viewer.h"

#include <imgui.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "app/viewer/gl_check.h"
#include "app/viewer/panel.h"
#include "app/viewer/read_back.h"
#include "app/viewer/viewer_app.h"
#include "app/viewer_core/screenshot.h"
#include "base/check.h"

namespace oc {

// Seconds of samples on screen past which quitting saves a recovery scene.
constexpr double kRecoverySeconds = 5.0;

int run_viewer(const RenderJob& job, const ViewFlags& flags) {
  try {  // a missing --screenshot-dir is created at start, or refused here
    if (!flags.screenshot_dir.empty() && prepare_screenshot_dir(flags.screenshot_dir))
      std::cerr << "octocloud: created the screenshot folder " << flags.screenshot_dir << "\n";
  } catch (const Error& e) {
    std::cerr << "octocloud: " << e.what() << "\n";
    return 1;
  }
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
      model_(job.model, job.build.max_octree_mb, job.max_memory_mb),
      handoff_(flags_, settings_, model_, render_, window_) {
  settings_.scene = job.scene;
  settings_.camera = job.camera;
  settings_.exposure = job.exposure;
  settings_.target_spp = job.spp;
  settings_.resolution = job.build.resolution;
  settings_.fill = job.build.fill;
  settings_.volume = volume_choices(job.build);
  settings_.screenshot_with_panel = flags.with_panel;
  model_.set_gpu_build(render_.on_gpu());
  settings_.aov = job.frame.aov;
  start_view_ = settings_.camera;
  // Tests: every frame takes at least this long (a slow machine, for the lost-tap test).
  if (const char* slow = std::getenv("OC_VIEWER_SLOW_FRAME_MS")) slow_frame_ms_ = std::atof(slow);
  // --size is the image's size: the window adds the panel and the status line around it.
  fb_scale_ = window.framebuffer_scale();
  unit_ = double(imgui_.scale()) * fb_scale_;
  int fw = 0, fh = 0;
  framebuffer_for_image(job.frame.width, job.frame.height, unit_, settings_.layout, fw, fh);
  window.resize_framebuffer(fw, fh);
  model_.load(job.model, settings_);
}

void ViewerApp::update_layout(int fw, int fh) {
  fb_scale_ = window_.framebuffer_scale();
  unit_ = double(imgui_.scale()) * fb_scale_;
  layout_ = compute_layout(fw, fh, unit_, settings_.layout);
}

int ViewerApp::run() {
  const Clock::time_point t0 = Clock::now();
  while (!window_.should_close()) frame();
  // Quitting with more than a few seconds of samples on screen: the view's scene is saved (and
  // said) so that the work can be had again (not for automation's --frames runs).
  if (flags_.frames == 0 && render_.accumulated_seconds() > kRecoverySeconds)
    handoff_.save_recovery_scene(layout_.image.w, layout_.image.h, render_.accumulated_seconds());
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

  if (slow_frame_ms_ > 0.0)
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(slow_frame_ms_));

  ViewportInput input = window_.take_input();
  if (input.scale_changed) imgui_.set_scale(window_.content_scale());
  int fw = 0, fh = 0;
  window_.framebuffer_size(fw, fh);
  update_layout(fw, fh);
  bool continuous = false;
  try {
    handle_input(input, continuous);
    handoff_.advance(continuous);  // the turntable
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  update_layout(fw, fh);  // Tab may have hidden or shown the UI
  follow_start_camera();
  const PixelRect image = layout_.image;

  // A frame counts towards --frames once the start model is shown (or failed to load).
  const bool counts = !model_.start_pending();
  const bool last = window_.should_close() ||
                    (flags_.frames > 0 && counts && frames_counted_ + 1 >= flags_.frames);
  if (last && !flags_.screenshot.empty())
    shot_ = ScreenshotRequest{true, flags_.with_panel, flags_.screenshot, true};

  if (image.empty()) {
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

  // The overlay's boxes for this view: eye to the model's centre sets the readable level.
  if (const WireframeBoxes* wire = model_.wire()) {
    const Camera& c = render_.shown_camera(settings_.camera);
    const Vec3d centre = (model_.bounds_lo() + model_.bounds_hi()) * 0.5;
    wire_range_ = wire_range(*wire, settings_.wire, length(centre - Vec3d(c.eye)),
                             double(c.fov_y_deg), image.h);
  } else {
    wire_range_ = WireRange{};
  }

  window_.feed_imgui_keys();
  imgui_.begin_frame();
  const PanelInfo info = panel_info(fw, fh);
  const bool panel_open = !settings_.layout.collapsed && !settings_.layout.ui_hidden;
  const PanelFrame panel_frame{layout_, fb_scale_, unit_, fw,
                               panel_open ? handoff_.toast_footer(layout_.panel, fb_scale_) : 0.0f};
  const PanelActions actions = draw_panel(settings_, info, panel_frame);
  draw_status_bar(settings_, info, panel_frame);
  draw_light_handle(input.ctrl_held || input.light_dx != 0.0 || input.light_dy != 0.0);
  if (!settings_.layout.ui_hidden) draw_help_overlay(settings_.show_help);
  handoff_.draw_toasts(layout_.panel, panel_open, layout_.image, fb_scale_);
  const bool ui_dragging = ImGui::IsAnyItemActive();
  imgui_.end_frame();

  try {
    handle_actions(actions);
    // A change to the settings becomes an undo step once it holds still (SettingsHistory).
    history_.observe(undo_state(), std::chrono::duration<double>(t0.time_since_epoch()).count());
    poll_model();
    if (shot_.pending) render_.settle();  // the PNG and its PFM / EXR: the same samples
    rendered_this_frame_ = render_.update(settings_, image.w, image.h, continuous || ui_dragging);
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
  if (c != ViewerModel::Change::None) handoff_.on_model_change(c);
  // No model at all (the start model failed): the sky and the ground, not a dark rectangle.
  if (c == ViewerModel::Change::Refused && !model_.has_octree() && !render_.has_octree())
    render_.show_octree(empty_scene_octree());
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
  // The image's rectangle in GL's bottom-left coordinates; nothing is drawn over it but the
  // wireframe.
  const PixelRect& r = layout_.image;
  const int gl_y = fh - r.y - r.h;
  glViewport(r.x, gl_y, r.w, r.h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(r.x, gl_y, r.w, r.h);
  render_.draw_image(r.x, gl_y, r.w, r.h);
  // The overlay uses the camera the image was rendered with, at the image's size.
  if (settings_.wireframe && model_.has_octree() && model_.wire()) {
    const Camera& c = render_.shown_camera(settings_.camera);
    const Vec3d centre = (model_.bounds_lo() + model_.bounds_hi()) * 0.5;
    const double d = length(centre - Vec3d(c.eye));
    const double radius = 0.5 * length(model_.bounds_hi() - model_.bounds_lo());
    wireframe_.draw(*model_.wire(), c, r.w, r.h, settings_.wire, wire_range_,
                    float(std::max(0.0, d - radius)), float(d + radius));
  }
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, fw, fh);
  // A screenshot (and its linear hand-off) waits for the full image and estimator, up to a
  // second (a running turntable keeps the preview: then it takes what is shown).
  shot_waited_ = shot_.pending ? shot_waited_ + 1 : 0;
  const bool full_image = !render_.previewing() || shot_waited_ > 60;
  if (shot_.pending && full_image && !shot_.with_panel) capture(shot_, r, fh);
  imgui_.draw();
  if (shot_.pending && full_image && shot_.with_panel) capture(shot_, PixelRect{0, 0, fw, fh}, fh);
}

void ViewerApp::capture(const ScreenshotRequest& request, const PixelRect& r, int fh) {
  shot_.pending = false;
  std::string path = request.path;
  try {
    if (path.empty())
      path = unique_screenshot_path(flags_.screenshot_dir,
                                    screenshot_file_name(std::time(nullptr), render_.shown_spp(),
                                                         ".png", render_.shown_cache_note()));
    const std::vector<uint8_t> rgba = read_back_buffer(r.x, fh - r.y - r.h, r.w, r.h);
    save_screenshot(path, rgba, r.w, r.h);
    screenshot_message_ = "saved " + path;
    std::cout << path << std::endl;
    handoff_.after_screenshot(path);  // the linear image beside it, and a toast
  } catch (const std::exception& e) {
    screenshot_message_ = e.what();
    handoff_.toasts().error(e.what());
    // On stderr too, as a failed scene save is (a screenshot key's failure is not only a toast).
    std::cerr << "octocloud: screenshot: " << e.what() << "\n";
    if (request.on_exit) exit_code_ = 1;
  }
}

PanelInfo ViewerApp::panel_info(int fw, int fh) const {
  PanelInfo p;
  render_.fill_panel(p, layout_.image.w, layout_.image.h);
  model_.fill_panel(p, settings_);
  p.rendering = rendered_this_frame_;
  p.fb_width = fw;
  p.fb_height = fh;
  p.image_width = layout_.image.w;
  p.image_height = layout_.image.h;
  p.wire_boxes = wire_range_.count;
  p.wire_level = wire_range_.level;
  p.ms_per_frame = frame_ms_;
  p.screenshot_message = screenshot_message_;
  p.background_status = render_.wait_status().text();  // the light cache being made
  p.error = error_;
  if (pending_build_) p.confirm_build = *pending_build_;
  handoff_.fill(p.file);
  if (!model_.has_octree() && !p.build_error.empty() && !p.building)
    p.file.failed_model = model_.failed_path();
  return p;
}

}  // namespace oc
