// The one execution contract, host side: a kernel run over an index range, buffers, uploads and
// downloads, scans and sorts. HostExec runs it on the CPU (TBB over host memory); CudaExec
// (octree/cuda/cuda_exec.cuh) on the GPU (launches and CUB over device memory). The octree
// pipeline (octree/build_pipeline.h) runs on either; the renderer's Devices
// (render/backend_renderer.h) are these executors with the renderer's verbs added
// (render/cpu_device.h, render/cuda/cuda_renderer.cu). Host code.
//
// An executor provides (memory of its kind: host for HostExec, device for CudaExec):
// clang-format off
//   template <class T> using Buffer = ...;   resize(count, what), release(), T* get() const, size(), swap()
//   void for_each(uint32_t n, const Kernel& k, const char* what);     k(i) for i < n
//   void synchronize();                      waits for every kernel so far
//   void upload(Buffer<T>&, const T* host, size_t count, const char* what);   and from a std::vector
//   void download(const Buffer<T>&, T* host, size_t count);           and into a std::vector (waits)
//   uint64_t exclusive_scan(const In* in, Out* out, uint32_t n);      returns the total
//   void sort_keys(Buffer<uint64_t>& keys, uint32_t n, int end_bit);  ascending, in place
//   void sort_pairs(Buffer<uint64_t>& keys, Buffer<uint64_t>& values, uint32_t n, int end_bit);  stable by key
//   uint64_t sort_scratch_bytes(uint32_t n, bool pairs);              what a sort allocates
// clang-format on
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace oc {

// The one host buffer: a std::vector behind the Buffer interface.
template <class T>
class HostBuffer {
 public:
  void resize(size_t count, const char* /*what*/) { v_.resize(count); }
  void release() { std::vector<T>().swap(v_); }
  T* get() const { return const_cast<T*>(v_.data()); }
  size_t size() const { return v_.size(); }
  void swap(HostBuffer& o) noexcept { v_.swap(o.v_); }
  std::vector<T>& vector() { return v_; }
  const std::vector<T>& vector() const { return v_; }

 private:
  std::vector<T> v_;
};

class HostExec {
 public:
  template <class T>
  using Buffer = HostBuffer<T>;

  // Synchronous: returns when every k(i) has run (TBB chunks of 64 indices).
  template <class Kernel>
  void for_each(uint32_t n, const Kernel& k, const char* /*what*/) {
    parallel_ranges(n, [&](uint32_t b, uint32_t e) {
      for (uint32_t i = b; i < e; ++i) k(i);
    });
  }
  // The same, but a chunk starts only while *cancel is false (an interruptible pass: the caller
  // discards whatever ran). Chunks of at most kCancelChunk items (TBB's simple partitioner; the
  // auto partitioner's chunks grow to thousands of pixels, 0.16 s of a very fine octree's pass
  // before a cancel was seen), so a cancel waits for at most one chunk a thread.
  static constexpr uint32_t kCancelChunk = 256;
  template <class Kernel>
  void for_each_cancellable(uint32_t n, const Kernel& k, const std::atomic<bool>& cancel) {
    parallel_chunks(n, kCancelChunk, [&](uint32_t b, uint32_t e) {
      if (cancel.load(std::memory_order_relaxed)) return;
      for (uint32_t i = b; i < e; ++i) k(i);
    });
  }
  void synchronize() {}

  template <class T>
  void upload(Buffer<T>& b, const T* host, size_t count, const char* what) {
    b.resize(count, what);
    std::copy(host, host + count, b.get());
  }
  template <class T>
  void upload(Buffer<T>& b, const std::vector<T>& host, const char* what) {
    upload(b, host.data(), host.size(), what);
  }
  template <class T>
  void download(const Buffer<T>& b, T* host, size_t count) {
    std::copy(b.get(), b.get() + count, host);
  }
  template <class T>
  void download(const Buffer<T>& b, std::vector<T>& host) {
    host = b.vector();
  }

  template <class In, class Out>
  uint64_t exclusive_scan(const In* in, Out* out, uint32_t n) {
    uint64_t sum = 0;
    for (uint32_t i = 0; i < n; ++i) {
      out[i] = Out(sum);
      sum += uint64_t(in[i]);
    }
    return sum;
  }
  void sort_keys(Buffer<uint64_t>& keys, uint32_t n, int end_bit);
  void sort_pairs(Buffer<uint64_t>& keys, Buffer<uint64_t>& values, uint32_t n, int end_bit);
  uint64_t sort_scratch_bytes(uint32_t n, bool pairs) const {
    return uint64_t(n) * (pairs ? 24u : 0u);
  }

 private:
  // f(begin, end) over [0, n) in parallel chunks.
  static void parallel_ranges(uint32_t n, const std::function<void(uint32_t, uint32_t)>& f);
  // f(begin, end) over [0, n) in chunks of chunk / 2 to chunk items (TBB simple partitioner).
  static void parallel_chunks(uint32_t n, uint32_t chunk,
                              const std::function<void(uint32_t, uint32_t)>& f);
};

}  // namespace oc
