// The render side: the path tracer each frame, the display surface and the shown image.
#include "app/viewer/viewer_render.h"

#include <glad/gl.h>
#define GLFW_INCLUDE_NONE  // GL comes from glad
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/renderer_factory.h"
#include "app/viewer/gl_check.h"
#include "app/viewer_core/colormap.h"
#include "base/check.h"

namespace oc {

namespace {
constexpr double kMotionHoldSeconds = 0.3;  // reduced resolution lasts this long after a change
// While the camera or a setting moves, the physical medium's paths stop after this many
// scattering events (a thick cloud's paths run to hundreds): the preview the status line names.
// The full estimator returns with the full-size image.
constexpr uint32_t kPreviewVolumeEvents = 16;
// A running pass whose view changed is stopped once it has run this long (seconds).
constexpr double kMinPassBeforeCancel = 0.1;

// The image is a GL texture: never larger than the GL allows (a wider window stretches it).
int max_texture_size() {
  static const int size = [] {
    GLint m = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &m);
    return m > 0 ? int(m) : 4096;
  }();
  return size;
}

// Seconds since the epoch (OC_VIEWER_LOG_PASSES's times: a test compares them across lines).
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
}  // namespace

ViewerRender::ViewerRender(const RenderJob& job, bool synchronous)
    : asked_backend_(job.backend), frame_(job.frame) {
  if (const char* log = std::getenv("OC_VIEWER_LOG_PASSES")) log_passes_ = log[0] == '1';
  try {
    renderer_ = make_renderer(job.backend, &renderer_note_);
  } catch (const Error& e) {
    // --backend cuda without a usable device: the viewer stays up on the CPU and says why.
    renderer_note_ = std::string("backend: cpu (asked for cuda: ") + e.what() + ")";
    renderer_ = make_cpu_renderer();
  }
  std::cerr << renderer_note_ << "\n";
  device_name_ = renderer_->device_name();
  const GLubyte* gl = glGetString(GL_RENDERER);
  gl_renderer_ = gl ? reinterpret_cast<const char*>(gl) : "unknown";
  if (renderer_->backend() == Backend::Cuda) {
    try {
      surface_ = make_interop_surface();
      surface_is_interop_ = true;
    } catch (const Error& e) {
      display_note_ = std::string("interop unavailable: ") + e.what();
    }
  }
  if (!surface_) surface_ = make_host_copy_surface();
  // The budget a pass may take; the CPU adds at most 1 spp per pass (its smallest step).
  const bool cuda = renderer_->backend() == Backend::Cuda;
  scheduler_ = cuda ? FrameScheduler(0.025, 64) : FrameScheduler(0.03, 1);
  async_passes_ = !cuda && !synchronous;
  deferred_cache_ = async_passes_;
  renderer_->set_light_cache_deferred(deferred_cache_);
  // A pass on the worker stops when the view changes under it (or on quitting).
  if (async_passes_) renderer_->set_cancel_flag(&cancel_pass_);
}

ViewerRender::~ViewerRender() {
  cancel_pass_ = true;              // quitting: a long pass stops at its next chunk
  if (pass_.valid()) pass_.wait();  // the worker still uses the renderer
}

void ViewerRender::show_octree(std::shared_ptr<const Octree> tree) {
  pending_tree_ = std::move(tree);
  has_octree_ = true;
}

double ViewerRender::event_wait(const ViewSettings& s, bool urgent, double idle_wait) const {
  const bool rendering = wants_samples(s);
  if (pass_.valid()) return 1.0 / 60.0;
  if (urgent || (rendering && Clock::now() >= motion_until_)) return 0.0;
  if (rendering) return 0.01;  // a moving preview is done: poll until the motion hold ends
  return idle_wait;
}

bool ViewerRender::update(const ViewSettings& s, int fw, int fh, bool interacting) {
  interacting_ = interacting_ || interacting;
  if (log_passes_ && !change_logged_ && have_applied_ && s.camera != pass_camera_) {
    std::printf("octocloud: view changed at %.3f\n", wall_seconds());
    std::fflush(stdout);
    change_logged_ = true;
  }
  const bool settle = std::exchange(settle_, false);
  if (pass_.valid()) {
    if (!settle && pass_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      // A pass that has run kMinPassBeforeCancel while the view it renders changed is stopped
      // (a change takes effect at once however long passes are); a shorter one finishes and is
      // shown, so a view changing every frame (the turntable) still shows each pass.
      const bool stale = pending_tree_ || s.scene != pass_scene_ || s.camera != pass_camera_ ||
                         fw != pass_fw_ || fh != pass_fh_;
      const double running = std::chrono::duration<double>(Clock::now() - pass_start_).count();
      if (!(stale && running >= kMinPassBeforeCancel)) return false;  // keep the last image
      cancel_pass_ = true;
      pass_.wait();
    }
    finish_pass();
    // Shown before the inputs move on: when they change every frame (the turntable, a long
    // drag), each finished pass is still seen, instead of being reset unseen by the next change.
    refresh_image(s.exposure);
  }
  // From here on no pass is in flight: the renderer is ours.
  if (pending_tree_) {
    const std::shared_ptr<const Octree> tree = std::move(pending_tree_);
    pending_tree_.reset();
    try {
      renderer_->set_octree(*tree);  // resets accumulation; all or nothing
      tree_ = tree;
      tree_has_coverage_ = !tree->coverage.empty();
      samples_done_ = renderer_->samples_done();
      image_dirty_ = false;  // the shown image stays until the first pass of the new octree
    } catch (const Error& e) {
      // Out of GPU memory, say: the renderer kept the old octree, which goes on rendering.
      octree_error_ = std::string(e.what()) + "; the previous octree is still shown";
    }
  }
  apply_inputs(s, fw, fh);
  if (deferred_cache_) update_light_cache();
  // The samples of a pass that ran on the worker, or a new exposure.
  refresh_image(s.exposure);
  // A reduced (moving) image gets one sample: it is a preview, replaced at full size once the
  // motion stops; sampling it further would only delay that.
  const bool reduced = applied_.frame.width != std::min(fw, max_texture_size()) ||
                       applied_.frame.height != std::min(fh, max_texture_size());
  const uint32_t target = reduced ? std::min<uint32_t>(1, s.target_spp) : s.target_spp;
  // Settling holds back only a pass that would run on the worker past this frame's capture; a
  // pass on this thread ends (and is tone-mapped) before it.
  if (has_octree_ && !s.paused && samples_done_ < target && !(settle && async_passes_)) {
    pass_scene_ = s.scene;  // what the pass renders, to tell when it goes stale
    pass_camera_ = s.camera;
    pass_fw_ = fw;
    pass_fh_ = fh;
    start_pass(target);
    // A pass on this thread (CUDA, --frames) is done: tone-map it now, so that this frame shows
    // it (the tone map before the pass would show it one frame late).
    if (!pass_.valid()) refresh_image(s.exposure);
    return true;
  }
  return false;
}

bool ViewerRender::read_linear(std::vector<float>& rgb, int& width, int& height, uint32_t& spp) {
  if (pass_.valid() || !have_applied_ || samples_done_ == 0) return false;
  renderer_->film().read_mean(rgb);
  width = applied_.frame.width;
  height = applied_.frame.height;
  spp = samples_done_;
  return true;
}

void ViewerRender::refresh_image(float exposure) {
  // Tone map after new samples, or when only the exposure changed (no reset for that).
  if (!has_octree_ || samples_done_ == 0 || (!image_dirty_ && exposure == shown_exposure_)) return;
  if (applied_.frame.aov != Aov::Beauty) {
    colormap_into_surface();
  } else {
    update_surface(exposure);
    shown_surface_ = surface_.get();
    aov_shown_ = false;
  }
  image_dirty_ = false;
  shown_exposure_ = exposure;
  shown_camera_ = applied_.camera;
  shown_spp_ = samples_done_;
  shown_cache_note_ = "";
  if (deferred_cache_ && applied_.frame.aov == Aov::Beauty && reads_light_cache(applied_.scene)) {
    if (renderer_->light_cache_wanted())
      shown_cache_note_ = "shadow-rays";
    else if (cache_samples_ < std::max<uint32_t>(1, applied_.scene.light_cache_samples))
      shown_cache_note_ = "light-cache-" + std::to_string(cache_samples_);
  }
  image_ready_ = true;
}

void ViewerRender::apply_inputs(const ViewSettings& s, int fw, int fh) {
  RenderInputs want;
  want.scene = s.scene;
  want.camera = s.camera;
  want.frame = frame_;  // seed and jitter from the command line
  want.frame.aov = s.aov;
  // Coverage density waits for the octree built with coverage; until it lands the shown octree
  // renders with uniform density.
  if (needs_coverage(want.scene) && !tree_has_coverage_) want.scene.density = Density::Uniform;
  const bool content_changed =
      !have_applied_ || want.scene != applied_.scene || want.camera != applied_.camera;
  const Clock::time_point now = Clock::now();
  if (content_changed && interacting_ && have_applied_) {
    if (now >= motion_until_)
      motion_divisor_ = scheduler_.motion_divisor(uint64_t(fw) * uint64_t(fh));
    motion_until_ = now + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(kMotionHoldSeconds));
  }
  interacting_ = false;
  const int divisor = now < motion_until_ ? motion_divisor_ : 1;
  want.frame.width = std::min(reduced_size(fw, divisor), max_texture_size());
  want.frame.height = std::min(reduced_size(fh, divisor), max_texture_size());
  // The preview while moving: the smaller image, and for the physical medium fewer scattering
  // events a path (brighter where multiple scattering is cut short, so it is labelled).
  preview_.clear();
  if (divisor > 1) {
    preview_ = "preview while moving: 1/" + std::to_string(divisor) + " size";
    if (want.scene.model == CloudModel::Physical &&
        want.scene.max_volume_bounces > kPreviewVolumeEvents) {
      want.scene.max_volume_bounces = kPreviewVolumeEvents;
      preview_ += ", " + std::to_string(kPreviewVolumeEvents) + " volume events";
    }
  }
  if (!have_applied_ || want != applied_) {
    renderer_->set_frame(want.scene, want.camera, want.frame);  // resets accumulation
    applied_ = want;
    have_applied_ = true;
    image_dirty_ = false;
    samples_done_ = renderer_->samples_done();
  }
}

void ViewerRender::update_light_cache() {
  if (std::optional<LightCacheResult> r = light_cache_thread_.poll()) {
    if (r->final) cache_asked_ = false;
    if (!r->error.empty()) {
      octree_error_ = "light cache: " + r->error + "; rendering with shadow rays";
      cache_asked_ = false;
    } else if (r->tree == tree_ && r->seed == applied_.frame.seed &&
               renderer_->set_light_cache(r->cache, r->scene, r->report, r->seconds)) {
      samples_done_ = renderer_->samples_done();  // a new accumulation with the cache
      image_dirty_ = false;
      light_cache_seconds_ = r->seconds;
      cache_samples_ = r->samples;
    }
  }
  // The scene reads no cache (shadow rays, the physical medium): nothing to make. An AOV frame
  // keeps the beauty's cache (and lets its refinement finish).
  if (!tree_ || !reads_light_cache(applied_.scene)) {
    if (cache_asked_) {
      light_cache_thread_.cancel();
      cache_asked_ = false;
    }
    return;
  }
  if (!renderer_->light_cache_wanted()) return;  // a cache is there (its refinement may run)
  cache_samples_ = 0;
  // Ask once per octree, cache-relevant scene and seed; a newer request cancels the running one.
  const bool same_request = cache_asked_ && cache_asked_tree_ == tree_ &&
                            same_light_cache(cache_asked_scene_, applied_.scene) &&
                            cache_asked_seed_ == applied_.frame.seed;
  if (same_request) return;
  light_cache_thread_.start(LightCacheRequest{tree_, applied_.scene, applied_.frame.seed});
  cache_asked_ = true;
  cache_asked_tree_ = tree_;
  cache_asked_scene_ = applied_.scene;
  cache_asked_seed_ = applied_.frame.seed;
}

void ViewerRender::start_pass(uint32_t target_spp) {
  cancel_pass_ = false;
  pass_start_ = Clock::now();
  pass_pixels_ = uint64_t(applied_.frame.width) * uint64_t(applied_.frame.height);
  pass_spp_ = scheduler_.spp_for_pass(pass_pixels_, target_spp - samples_done_);
  Renderer* r = renderer_.get();
  const uint32_t spp = pass_spp_;
  auto run = [r, spp] {
    const Clock::time_point t0 = Clock::now();
    r->render_pass(spp);
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (async_passes_) {
    pass_ = std::async(std::launch::async, [run] {
      struct Wake {  // wake the UI thread's event wait when the pass ends, also on an exception
        ~Wake() { glfwPostEmptyEvent(); }
      } wake;
      return run();
    });
  } else {
    std::promise<double> done;
    try {
      done.set_value(run());
    } catch (...) {
      done.set_exception(std::current_exception());
    }
    pass_ = done.get_future();
    finish_pass();
  }
}

void ViewerRender::finish_pass() {
  std::future<double> f = std::move(pass_);
  const double seconds = f.get();  // rethrows the pass's exception at the frame boundary
  // A stopped pass added nothing (the accumulation restarted): its time says nothing of the rate.
  if (!cancel_pass_.load()) scheduler_.record_pass(seconds, pass_pixels_, pass_spp_);
  if (log_passes_) {
    const double now = wall_seconds();
    if (!cancel_pass_.load()) change_logged_ = false;
    std::printf("octocloud: pass %s at %.3f: %u spp, %dx%d, %.1f ms, eye %.6f %.6f %.6f\n",
                cancel_pass_.load() ? "stopped" : "shown", now, renderer_->samples_done(),
                applied_.frame.width, applied_.frame.height, seconds * 1e3, pass_camera_.eye.x,
                pass_camera_.eye.y, pass_camera_.eye.z);
    std::fflush(stdout);
  }
  cancel_pass_ = false;
  last_pass_ms_ = seconds * 1e3;
  samples_done_ = renderer_->samples_done();
  // The time in this accumulation (a restart, seen as fewer samples than before, starts it over).
  if (samples_done_ <= accumulated_spp_) accumulated_seconds_ = 0.0;
  if (samples_done_ > 0) accumulated_seconds_ += seconds;
  accumulated_spp_ = samples_done_;
  light_cache_seconds_ = renderer_->stats().light_cache_seconds;
  image_dirty_ = true;
  // The error from the image's own noise (app/noise_estimate.h): a host copy of the mean at
  // about 1, 2, 4, ... spp of one accumulation (a new one, or a smaller image while the camera
  // moves, starts it again).
  const uint64_t accumulation = uint64_t(applied_.frame.width) << 32 | applied_.frame.height;
  if (samples_done_ < noise_spp_ || accumulation != noise_frame_) {
    noise_ = NoiseEstimate();
    noise_frame_ = accumulation;
  }
  noise_spp_ = samples_done_;
  if (noise_.wants(samples_done_)) {
    renderer_->film().read_mean(noise_rgb_);
    noise_.observe(samples_done_, noise_rgb_);
  }
}

void ViewerRender::tonemap_into_surface(float exposure) {
  surface_->resize(applied_.frame.width, applied_.frame.height);
  DeviceFilm* device_film = renderer_->device_film();
  const DisplaySurface::Pixels px = surface_->map();
  try {
    const ToneMap tone{exposure, /*flip_y=*/true};
    if (!px.device)
      renderer_->film().tonemap(HostPixels{px.rgba}, tone);
    else if (device_film)
      device_film->tonemap(DevicePixels{px.rgba}, tone);
    else
      throw Error("the interop display needs a film in device memory (the CUDA backend)");
  } catch (...) {
    surface_->unmap(/*upload=*/false);
    throw;
  }
  surface_->unmap(/*upload=*/true);
}

void ViewerRender::update_surface(float exposure) {
  try {
    tonemap_into_surface(exposure);
  } catch (const Error& e) {
    if (!surface_is_interop_) throw;
    // Interop failed (registration or mapping): fall back to the copy through host memory.
    display_note_ = std::string("interop failed, using the host copy: ") + e.what();
    std::cerr << "octocloud: " << display_note_ << "\n";
    surface_.reset();
    shown_surface_ = nullptr;
    surface_ = make_host_copy_surface();
    surface_is_interop_ = false;
    tonemap_into_surface(exposure);
  }
}

void ViewerRender::colormap_into_surface() {
  if (!aov_surface_) aov_surface_ = make_host_copy_surface();
  const int w = applied_.frame.width, h = applied_.frame.height;
  renderer_->film().read_mean(aov_means_);
  aov_range_ = aov_value_range(applied_.frame.aov, aov_means_);
  aov_surface_->resize(w, h);
  const DisplaySurface::Pixels px = aov_surface_->map();
  colormap_image(aov_means_, w, h, aov_range_, /*flip_y=*/true, px.rgba);
  aov_surface_->unmap(/*upload=*/true);
  shown_surface_ = aov_surface_.get();
  aov_shown_ = true;
}

void ViewerRender::draw_image(int x, int y, int w, int h) {
  if (image_ready_ && shown_surface_)
    image_pass_.draw(shown_surface_->texture(), shown_surface_->width(), shown_surface_->height(),
                     x, y, w, h);
}

void ViewerRender::fill_panel(PanelInfo& p, int fw, int fh) const {
  p.backend = backend_name(renderer_->backend());
  p.device = device_name_;
  p.display_path = surface_->name();
  p.gl_renderer = gl_renderer_;
  // The note says why a backend was chosen; nothing to say when it is the one asked for.
  const bool as_asked = asked_backend_ == renderer_->backend();
  p.renderer_note = as_asked ? display_note_
                             : renderer_note_ + (display_note_.empty() ? "" : "; " + display_note_);
  p.spp_done = samples_done_;
  p.render_width = have_applied_ ? applied_.frame.width : fw;
  p.render_height = have_applied_ ? applied_.frame.height : fh;
  p.pass_ms = last_pass_ms_;
  p.pass_running = pass_.valid();
  p.samples_per_second = scheduler_.samples_per_second();
  p.preview = preview_;
  // Only for the accumulation on screen (set_frame or a new cache restarts it at 0).
  p.relmse_estimate = noise_spp_ <= samples_done_ ? noise_.relmse() : -1.0;
  p.light_cache_seconds = light_cache_seconds_;
  p.aov_range = aov_range_;
  p.aov_shown = aov_shown_ && image_ready_;
}

}  // namespace oc
