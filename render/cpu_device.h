// The CPU backend's Device policy (render/backend_renderer.h): host memory and TBB's
// parallel_for. Used by the CPU renderer and by the light cache built off the renderer
// (render/light_cache_host.h). Host code.
#pragma once

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "render/renderer.h"

namespace oc {

// Host memory: a std::vector behind the Buffer interface of backend_renderer.h.
template <class T>
class HostBuffer {
 public:
  void resize(size_t count, const char* /*what*/) { v_.resize(count); }
  T* get() { return v_.data(); }
  const T* get() const { return v_.data(); }
  size_t size() const { return v_.size(); }
  void swap(HostBuffer& o) noexcept { v_.swap(o.v_); }
  std::vector<T>& vector() { return v_; }
  const std::vector<T>& vector() const { return v_; }

 private:
  std::vector<T> v_;
};

class CpuDevice {
 public:
  static constexpr Backend kBackend = Backend::Cpu;
  static constexpr bool kHostMemory = true;
  template <class T>
  using Buffer = HostBuffer<T>;

  std::string name() const {
    return "CPU (" + std::to_string(std::thread::hardware_concurrency()) + " threads)";
  }

  // Synchronous: returns when every kernel(i) has run.
  template <class Kernel>
  void for_each(uint32_t n, const Kernel& k, const char* /*what*/) {
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 64),
                      [&](const tbb::blocked_range<uint32_t>& r) {
                        for (uint32_t i = r.begin(); i != r.end(); ++i) k(i);
                      });
  }
  template <class F>
  double timed(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  void synchronize() {}

  template <class T>
  void upload(Buffer<T>& b, const std::vector<T>& host, const char*) {
    b.vector() = host;
  }
  template <class T>
  void download(const Buffer<T>& b, std::vector<T>& host) {
    host = b.vector();
  }
  template <class T>
  void copy_to_host(const Buffer<T>& b, T* host, size_t count) {
    std::memcpy(host, b.get(), count * sizeof(T));
  }
  template <class T>
  void fill_zero(Buffer<T>& b) {
    std::fill(b.vector().begin(), b.vector().end(), T{});
  }
  // Host memory: within --max-memory-mb, checked by the caller.
  bool memory(uint64_t&, uint64_t&) const { return false; }
  void check_room(uint64_t, const char*) const {}
  // The CPU renders every pass with RenderPassKernel.
  bool custom_pass(const RenderParams&, const FilmView&, uint32_t, uint32_t) { return false; }
};

}  // namespace oc
