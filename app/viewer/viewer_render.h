// The viewer's render side: the renderer, the display surface the image goes through, the frame
// scheduler, the pass in flight, the inputs last applied and the image shown. The only place the
// viewer touches the Renderer: the rule that no pass may be in flight while the renderer is
// touched (a CPU pass runs on a worker) is kept inside this class. An octree enters through
// show_octree (OctreeSink; the model side, app/viewer_core/viewer_model.h, calls it) and is
// applied at the next point where no pass is in flight. UI thread only; needs the window's GL
// context current.
#pragma once

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/noise_estimate.h"
#include "app/render_job.h"
#include "app/viewer/display_surface.h"
#include "app/viewer/image_pass.h"
#include "app/viewer_core/frame_scheduler.h"
#include "app/viewer_core/light_cache_thread.h"
#include "app/viewer_core/render_inputs.h"
#include "app/viewer_core/view_settings.h"
#include "app/viewer_core/viewer_model.h"
#include "render/renderer.h"

namespace oc {

class ViewerRender final : public OctreeSink {
 public:
  // The job's backend (the CPU, with a note, when CUDA is not usable) and frame settings (seed,
  // jitter, AOV; the size follows the window). synchronous: every pass on the UI thread (--frames
  // runs, for determinism); otherwise CPU passes run on a worker.
  ViewerRender(const RenderJob& job, bool synchronous);
  ~ViewerRender() override;  // waits for a pass in flight

  void show_octree(std::shared_ptr<const Octree> tree) override;
  bool has_octree() const { return has_octree_; }  // one was given (it may not be shown yet)

  // Once a frame: takes a finished pass, applies a new octree and changed inputs (only real
  // changes restart accumulation), tone-maps new samples and starts the next pass while samples
  // are wanted. interacting: continuous input (a drag) this frame, for the reduced preview.
  // Returns true when a pass was started. Throws (a failed pass, a surface failure).
  bool update(const ViewSettings& settings, int fb_width, int fb_height, bool interacting);
  // Draws the shown image over the current GL viewport, whose bottom-left corner is (x, y) and
  // size width x height framebuffer pixels (nothing before the first image).
  void draw_image(int x, int y, int width, int height);
  // The camera of the shown image, for the wireframe overlay; `fallback` before the first image.
  const Camera& shown_camera(const Camera& fallback) const {
    return image_ready_ ? shown_camera_ : fallback;
  }
  // Seconds the UI may wait for events: 0 while rendering (or `urgent`), a 60 Hz frame while a
  // pass is in flight on the worker (its end wakes the wait), else idle_wait.
  double event_wait(const ViewSettings& settings, bool urgent, double idle_wait) const;

  // The reason the last octree could not be uploaded (out of GPU memory, say), once; empty when
  // none. The renderer kept the octree before it, which goes on rendering.
  std::string take_octree_error() { return std::exchange(octree_error_, std::string()); }

  // For a screenshot: the next update() waits for the pass in flight and starts none, so that the
  // image it shows is the whole accumulation (read_linear then reads the same samples).
  void settle() { settle_ = true; }
  // The accumulated linear image (RGB floats, rows top to bottom) at the renderer's current size
  // and its spp; false (nothing read) while a pass is in flight or before the first sample.
  bool read_linear(std::vector<float>& rgb, int& width, int& height, uint32_t& spp);
  // Seed, jitter and AOV of the renders (the size follows the window).
  const FrameSettings& frame_settings() const { return frame_; }

  // The renderer is the CUDA backend (the octree is then built on the GPU, app/backend_octree.h).
  bool on_gpu() const { return renderer_->backend() == Backend::Cuda; }

  // The light cache being made off the frame loop (CPU backend), for the status line.
  WaitStatus wait_status() const { return light_cache_thread_.status(); }
  bool making_light_cache() const { return light_cache_thread_.busy(); }

  uint32_t samples_done() const { return samples_done_; }
  // Seconds of passes in the accumulation on screen (what quitting would lose).
  double accumulated_seconds() const { return samples_done_ > 0 ? accumulated_seconds_ : 0.0; }
  uint32_t shown_spp() const { return shown_spp_; }  // samples per pixel of the shown image
  // Whether the frame is the preview of a moving camera (screenshots wait for the full image).
  bool previewing() const { return !preview_.empty(); }
  // The shown image reads the light cache's scene but was lit by shadow rays (the cache was
  // still being made).
  // How the light reaching the shown image's voxels was estimated, when not by the scene's whole
  // light cache: "shadow-rays" (while the cache is being made) or "light-cache-K" (a level of K
  // samples a leaf, while it is refined); "" otherwise. Screenshot names carry it.
  const std::string& shown_cache_note() const { return shown_cache_note_; }
  double samples_per_second() const { return scheduler_.samples_per_second(); }
  // The renderer, display and pass figures of the panel.
  void fill_panel(PanelInfo& p, int fb_width, int fb_height) const;

 private:
  using Clock = std::chrono::steady_clock;

  bool wants_samples(const ViewSettings& settings) const {
    return has_octree_ && !settings.paused && samples_done_ < settings.target_spp;
  }
  void apply_inputs(const ViewSettings& settings, int fb_width, int fb_height);
  // Takes a finished light cache (when it still fits the octree and scene) and asks for the one
  // the frame needs; no pass in flight.
  void update_light_cache();
  void start_pass(uint32_t target_spp);
  void finish_pass();
  // Tone-maps into the surface when samples were added or the exposure changed.
  void refresh_image(float exposure);
  // An AOV frame: the film's means through the colour map (app/viewer_core/colormap.h) into the
  // host-copy surface kept for AOVs (both backends: the means are read into host memory).
  void colormap_into_surface();
  void tonemap_into_surface(float exposure);
  void update_surface(float exposure);  // tonemap_into_surface, falling back to the host copy

  Backend asked_backend_;
  FrameSettings frame_;  // seed, jitter, AOV of the job
  std::unique_ptr<Renderer> renderer_;
  std::string renderer_note_;
  std::string device_name_;
  std::string gl_renderer_;
  std::unique_ptr<DisplaySurface> surface_;
  std::unique_ptr<DisplaySurface> aov_surface_;  // host copy, made at the first AOV image
  DisplaySurface* shown_surface_ = nullptr;      // the one holding the shown image
  std::vector<float> aov_means_;                 // host scratch of colormap_into_surface
  ValueRange aov_range_;                         // of the shown AOV image
  bool aov_shown_ = false;
  bool surface_is_interop_ = false;
  std::string display_note_;
  ImagePass image_pass_;
  FrameScheduler scheduler_{0.03, 1};

  bool has_octree_ = false;
  bool tree_has_coverage_ = false;              // the octree in the renderer has per-leaf coverage
  std::shared_ptr<const Octree> pending_tree_;  // shown from the next point without a pass
  std::shared_ptr<const Octree> tree_;          // the octree in the renderer (host copy)
  std::string octree_error_;
  RenderInputs applied_;  // what the renderer was last given (set_frame)
  bool have_applied_ = false;
  bool image_ready_ = false;  // the surface holds a tone-mapped image
  bool image_dirty_ = false;  // samples were added since the last tone map
  float shown_exposure_ = 0.0f;
  Camera shown_camera_;     // the camera of the image on the surface (for the overlay)
  uint32_t shown_spp_ = 0;  // its samples per pixel (screenshot names)
  std::string shown_cache_note_;
  uint32_t cache_samples_ = 0;  // light samples a leaf of the cache installed in the renderer

  // CPU passes run on a worker (one in flight) so that the window stays responsive while a pass
  // takes longer than a frame; the renderer is touched only when none is in flight. CUDA passes
  // (short) and synchronous (--frames) runs stay on the UI thread.
  bool async_passes_ = false;
  // From std::async: its destructor waits for the pass. Declared after renderer_, so destroyed
  // (joined) before it.
  std::future<double> pass_;  // seconds the pass took
  uint64_t pass_pixels_ = 0;
  uint32_t pass_spp_ = 0;
  bool interacting_ = false;  // continuous input since the inputs were last applied
  bool settle_ = false;       // settle(): finish the pass in flight, start none this update
  // Renderer figures read between passes (reading them during a pass would race).
  uint32_t samples_done_ = 0;
  NoiseEstimate noise_;           // the accumulation's error from its own noise
  uint32_t noise_spp_ = 0;        // samples_done_ at its last look
  uint64_t noise_frame_ = 0;      // the image size it looked at
  std::vector<float> noise_rgb_;  // host scratch
  double last_pass_ms_ = 0.0;
  // OC_VIEWER_LOG_PASSES=1 (tests): each finished or stopped pass on stdout with the wall-clock
  // time, so a test can measure how soon a change is shown.
  bool log_passes_ = false;
  bool change_logged_ = false;        // the view's change since the last shown pass was logged
  double accumulated_seconds_ = 0.0;  // pass time since the accumulation last restarted
  uint32_t accumulated_spp_ = 0;      // samples_done_ when it was last added to
  double light_cache_seconds_ = 0.0;

  // CPU backend: the light cache is made on its own thread while the passes go on with shadow
  // rays (the same expectation); CUDA builds it inside the pass (milliseconds).
  bool deferred_cache_ = false;
  LightCacheThread light_cache_thread_;
  std::shared_ptr<const Octree> cache_asked_tree_;  // the latest request's octree and scene
  Scene cache_asked_scene_;
  uint32_t cache_asked_seed_ = 0;
  bool cache_asked_ = false;

  // Reduced resolution while the camera or a slider moves.
  Clock::time_point motion_until_{};
  int motion_divisor_ = 1;
  std::string preview_;  // what the preview changes while moving (empty: the full estimator)
  // The pass on the worker: a flag that stops it (Renderer::set_cancel_flag), when it started and
  // the view it renders (a change makes it stale).
  std::atomic<bool> cancel_pass_{false};
  Clock::time_point pass_start_{};
  Scene pass_scene_;
  Camera pass_camera_;
  int pass_fw_ = 0, pass_fh_ = 0;
};

}  // namespace oc
