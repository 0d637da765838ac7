// The CPU backend's Device policy (render/backend_renderer.h): host memory and TBB's
// parallel_for, through the CPU executor. Used by the CPU renderer and by the light cache built off
// the renderer (render/light_cache_host.h). Host code.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "octree/host_exec.h"
#include "render/renderer.h"

namespace oc {

// The CPU executor (octree/host_exec.h: TBB over host memory, HostBuffer) with the renderer's
// verbs.
class CpuDevice : public HostExec {
 public:
  static constexpr Backend kBackend = Backend::Cpu;
  static constexpr bool kHostMemory = true;

  std::string name() const {
    return "CPU (" + std::to_string(std::thread::hardware_concurrency()) + " threads)";
  }
  template <class F>
  double timed(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  template <class T>
  void fill_zero(Buffer<T>& b) {
    std::fill(b.vector().begin(), b.vector().end(), T{});
  }
  // Host memory: within --max-memory-mb, checked by the caller.
  bool memory(uint64_t&, uint64_t&) const { return false; }
  void check_room(uint64_t, const char*) const {}
  // Pixels in rows (one thread walks a range; no warps to keep together).
  template <class K>
  void for_each_pixel(uint32_t w, uint32_t h, const K& k, const char* what) {
    if (cancel_)
      for_each_cancellable(w * h, k, *cancel_);
    else
      for_each(w * h, k, what);
  }
  // A flag that stops a pass between chunks of at most 256 pixels (null: none); the renderer
  // discards a stopped pass (BackendRenderer::render_pass).
  void set_cancel(const std::atomic<bool>* cancel) { cancel_ = cancel; }
  bool cancelled() const { return cancel_ && cancel_->load(); }
  // The CPU renders every pass with RenderPassKernel.
  bool custom_pass(const RenderParams&, const FilmView&, uint32_t, uint32_t) { return false; }

 private:
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace oc
