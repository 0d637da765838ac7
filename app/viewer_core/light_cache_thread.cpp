#include "app/viewer_core/light_cache_thread.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <new>

#include "render/light_cache_host.h"

namespace oc {

LightCacheThread::LightCacheThread() : worker_([this] { run(); }) {}

LightCacheThread::~LightCacheThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    pending_.reset();
    cancel_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

uint64_t LightCacheThread::start(LightCacheRequest request) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_ = std::move(request);
  pending_id_ = ++latest_id_;
  done_.reset();
  cancel_ = true;  // the running build (if any) gives up at its next step
  wake_.notify_all();
  return pending_id_;
}

void LightCacheThread::cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.reset();
  ++latest_id_;  // a result still on its way belongs to no request
  done_.reset();
  cancel_ = true;
}

std::optional<LightCacheResult> LightCacheThread::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!done_ || done_->id != latest_id_) return std::nullopt;
  std::optional<LightCacheResult> r = std::move(done_);
  done_.reset();
  return r;
}

bool LightCacheThread::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_.has_value() || (running_ && pending_id_ == latest_id_) ||
         (done_ && done_->id == latest_id_);
}

WaitStatus LightCacheThread::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (pending_) return WaitStatus{"making the light cache", 0.0f};
  if (running_ && pending_id_ == latest_id_) {
    const uint32_t level = level_samples_.load();
    // In words (issue 22): the level the image uses and where the build heads, then the whole
    // build's progress: "refining the light cache (64 of 4096 samples a leaf) 30%".
    return WaitStatus{level == 0 ? std::string("making the light cache")
                                 : "refining the light cache (" + std::to_string(level) + " of " +
                                       std::to_string(running_samples_) + " samples a leaf)",
                      progress_.load()};
  }
  return WaitStatus{};
}

void LightCacheThread::run() {
  for (;;) {
    LightCacheRequest request;
    uint64_t id = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || pending_.has_value(); });
      if (quit_) return;
      request = std::move(*pending_);
      pending_.reset();
      id = pending_id_;
      cancel_ = false;  // under the lock: a start() after this point cancels this request
      running_ = true;
      progress_ = 0.0f;
      level_samples_ = 0;
      running_samples_ = std::max<uint32_t>(1, request.scene.light_cache_samples);
    }
    LightCacheResult result;
    result.id = id;
    result.tree = request.tree;
    result.scene = request.scene;
    result.seed = request.seed;
    result.samples = std::max<uint32_t>(1, request.scene.light_cache_samples);
    bool finished = true;
    const auto t0 = std::chrono::steady_clock::now();
    auto seconds = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    try {
      LightCacheControl ctl;
      ctl.cancel = &cancel_;
      ctl.progress = [this](float f) { progress_ = f; };
      // Each level but the last: handed out at once (a copy), replacing an undelivered one.
      const LightCacheLevelSink on_level = [&](const std::vector<float>& cache, uint32_t k) {
        LightCacheResult level = result;
        level.cache = cache;
        level.samples = k;
        level.final = false;
        level.seconds = seconds();
        level_samples_ = k;
        std::lock_guard<std::mutex> lock(mutex_);
        if (id == latest_id_) done_ = std::move(level);
      };
      std::optional<std::vector<float>> cache = compute_light_cache_on_cpu(
          *request.tree, request.scene, request.seed, ctl, result.report, on_level);
      if (cache)
        result.cache = std::move(*cache);
      else
        finished = false;  // cancelled: a newer request (or none) supersedes it
    } catch (const std::bad_alloc&) {
      result.error = "out of memory while making the light cache";
    } catch (const std::exception& e) {
      result.error = e.what();
    }
    result.seconds = seconds();
    std::lock_guard<std::mutex> lock(mutex_);
    running_ = false;
    if (finished && id == latest_id_) done_ = std::move(result);
  }
}

}  // namespace oc
