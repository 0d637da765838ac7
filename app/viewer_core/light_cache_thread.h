// Makes light caches off the UI thread (one worker std::thread, the CPU kernels through
// render/light_cache_host.h). Progressive: each request's cache is delivered at 1, 4, 16, ...
// light samples a leaf and then at all of them (render/light_cache_build.h), the last the very
// cache the renderer would make itself. A new request cancels the running one (checked between
// steps of the build: runs of leaves); only the latest request's results are delivered, the
// newest level first. Nothing here touches GL or the renderer. Host memory only.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "app/viewer_core/wait_status.h"
#include "octree/octree.h"
#include "render/light_cache_build.h"
#include "render/scene.h"

namespace oc {

struct LightCacheRequest {
  std::shared_ptr<const Octree> tree;  // kept alive by the request
  Scene scene;
  uint32_t seed = 1;
};

struct LightCacheResult {
  uint64_t id = 0;
  std::shared_ptr<const Octree> tree;  // the request's
  Scene scene;
  uint32_t seed = 1;
  std::vector<float> cache;  // one float per leaf (empty on error)
  uint32_t samples = 0;      // light samples a leaf of this level
  bool final = true;         // the last level (scene.light_cache_samples), or an error
  LightCacheReport report;
  double seconds = 0.0;  // wall clock of the build up to this level
  std::string error;     // empty on success
};

class LightCacheThread {
 public:
  LightCacheThread();
  ~LightCacheThread();  // cancels the running request and joins
  LightCacheThread(const LightCacheThread&) = delete;
  LightCacheThread& operator=(const LightCacheThread&) = delete;

  // Queues a request (replacing a queued one, cancelling a running one); returns its id.
  uint64_t start(LightCacheRequest request);
  // Drops the queued request and cancels the running one; nothing is delivered for them.
  void cancel();
  // The latest request's newest level not yet delivered (each delivered once), else nothing.
  std::optional<LightCacheResult> poll();
  bool busy() const;  // from start() until the latest request's last level is polled (or cancel())
  WaitStatus status() const;

 private:
  void run();

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<LightCacheRequest> pending_;
  uint64_t pending_id_ = 0, latest_id_ = 0;
  std::optional<LightCacheResult> done_;
  bool running_ = false, quit_ = false;
  uint32_t running_samples_ = 0;  // the running request's light samples a leaf (under mutex_)
  std::atomic<bool> cancel_{false};
  std::atomic<float> progress_{0.0f};
  std::atomic<uint32_t> level_samples_{0};  // the running request's last level done (0: none)
  std::thread worker_;                      // last member: starts after the others exist
};

}  // namespace oc
