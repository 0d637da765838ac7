// The one owning device allocation (device memory) of the CUDA code: the renderer's buffers, the
// octree build's and the benchmarks'. Allocation failures name what did not fit.
//
// Two ways to allocate, chosen by the thread: by default cudaMalloc (and a synchronising
// cudaFree), the renderer's long-lived buffers; inside a StreamOrderedAllocation scope, from the
// stream-ordered allocator on that scope's stream (cudaMallocAsync; freed with cudaFreeAsync on
// the legacy default stream, which waits for the scope's stream), so that an octree rebuild
// reuses the pool's memory instead of cudaMalloc and cudaFree for each of its few dozen buffers,
// and a buffer handed to another owner may outlive the stream. A buffer remembers how it was
// allocated.
#pragma once

#include <cuda_runtime.h>

#include <cstddef>
#include <string>
#include <utility>

#include "octree/cuda/cuda_check.h"

namespace oc {

namespace detail {
inline cudaStream_t& allocation_stream() {
  thread_local cudaStream_t s = nullptr;
  return s;
}
}  // namespace detail

// While it lives, this thread's DeviceBuffers allocate on `stream` (stream-ordered).
class StreamOrderedAllocation {
 public:
  explicit StreamOrderedAllocation(cudaStream_t stream) : old_(detail::allocation_stream()) {
    detail::allocation_stream() = stream;
  }
  ~StreamOrderedAllocation() { detail::allocation_stream() = old_; }
  StreamOrderedAllocation(const StreamOrderedAllocation&) = delete;
  StreamOrderedAllocation& operator=(const StreamOrderedAllocation&) = delete;

 private:
  cudaStream_t old_;
};

template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  ~DeviceBuffer() { release(); }

  // Reallocates only when the size grows; `what` names the buffer in error messages.
  void resize(size_t count, const char* what) {
    if (count <= capacity_) {
      size_ = count;
      return;
    }
    release();
    if (count == 0) return;
    stream_ = detail::allocation_stream();
    ordered_ = stream_ != nullptr;
    const cudaError_t e =
        ordered_ ? cudaMallocAsync(reinterpret_cast<void**>(&ptr_), count * sizeof(T), stream_)
                 : cudaMalloc(&ptr_, count * sizeof(T));
    if (e != cudaSuccess) {
      (void)cudaGetLastError();
      ptr_ = nullptr;
      throw Error(std::string("out of GPU memory: ") + what + " needs " +
                  std::to_string((count * sizeof(T) + 1048575) / 1048576) + " MiB (" +
                  cudaGetErrorString(e) + ")");
    }
    size_ = capacity_ = count;
  }
  // Returns once `host` has been read (it may go away after the call).
  void upload(const T* host, size_t count, const char* what) {
    resize(count, what);
    if (!count) return;
    if (ordered_) {
      CUDA_CHECK(cudaMemcpyAsync(ptr_, host, count * sizeof(T), cudaMemcpyHostToDevice, stream_));
      CUDA_CHECK(cudaStreamSynchronize(stream_));
    } else {
      CUDA_CHECK(cudaMemcpy(ptr_, host, count * sizeof(T), cudaMemcpyHostToDevice));
    }
  }
  void release() {
    if (ptr_) {
      if (ordered_)
        cudaFreeAsync(ptr_, cudaStreamLegacy);
      else
        cudaFree(ptr_);
    }
    ptr_ = nullptr;
    size_ = capacity_ = 0;
  }
  void swap(DeviceBuffer& o) noexcept {
    std::swap(ptr_, o.ptr_);
    std::swap(size_, o.size_);
    std::swap(capacity_, o.capacity_);
    std::swap(ordered_, o.ordered_);
    std::swap(stream_, o.stream_);
  }
  T* get() const { return ptr_; }
  size_t size() const { return size_; }

 private:
  T* ptr_ = nullptr;
  size_t size_ = 0, capacity_ = 0;
  bool ordered_ = false;           // from the stream-ordered allocator
  cudaStream_t stream_ = nullptr;  // the stream it was allocated on (ordered_)
};

}  // namespace oc
