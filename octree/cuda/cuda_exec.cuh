// The CUDA executor (the GPU side of the one execution contract, octree/host_exec.h): kernels
// launched over an index range on one stream, uploads and downloads, CUB's radix sort and
// exclusive scan, over DeviceBuffer (octree/cuda/device_buffer.h). The octree build runs its
// pipeline (octree/build_pipeline.h) on it; the CUDA renderer's device (render/cuda) is one with
// the renderer's verbs added. Device memory; host-callable, compiled by nvcc.
#pragma once

#include <cuda_runtime.h>

#include <algorithm>
#include <cstdint>
#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_scan.cuh>
#include <vector>

#include "octree/cuda/cuda_check.h"
#include "octree/cuda/device_buffer.h"
#include "octree/cuda/launch.cuh"

namespace oc {

namespace cuda_exec_detail {
template <class Out>
struct AddAs {
  __host__ __device__ Out operator()(Out a, Out b) const { return a + b; }
};
}  // namespace cuda_exec_detail

class CudaExec {
 public:
  template <class T>
  using Buffer = DeviceBuffer<T>;

  // block: threads a block of every for_each launch.
  CudaExec(cudaStream_t stream, int block) : stream_(stream), block_(block) {}

  // Asynchronous on the stream; launch errors name the kernel.
  template <class Kernel>
  void for_each(uint32_t n, const Kernel& k, const char* what) {
    cuda_parallel_for(n, k, block_, stream_, what);
  }
  void synchronize() { CUDA_CHECK(cudaStreamSynchronize(stream_)); }
  cudaStream_t stream() const { return stream_; }

  template <class In, class Out>
  uint64_t exclusive_scan(const In* in, Out* out, uint32_t n) {
    if (n == 0) return 0;
    size_t bytes = 0;
    CUDA_CHECK(cub::DeviceScan::ExclusiveScan(nullptr, bytes, in, out,
                                              cuda_exec_detail::AddAs<Out>{}, Out(0), n, stream_));
    temp_.resize(bytes, "the scan's scratch");
    CUDA_CHECK(cub::DeviceScan::ExclusiveScan(temp_.get(), bytes, in, out,
                                              cuda_exec_detail::AddAs<Out>{}, Out(0), n, stream_));
    Out last_out = 0;
    In last_in = 0;
    CUDA_CHECK(
        cudaMemcpyAsync(&last_out, out + (n - 1), sizeof(Out), cudaMemcpyDeviceToHost, stream_));
    CUDA_CHECK(
        cudaMemcpyAsync(&last_in, in + (n - 1), sizeof(In), cudaMemcpyDeviceToHost, stream_));
    CUDA_CHECK(cudaStreamSynchronize(stream_));
    return uint64_t(last_out) + uint64_t(last_in);
  }

  void sort_keys(Buffer<uint64_t>& keys, uint32_t n, int end_bit) {
    if (n < 2) return;
    alt_keys_.resize(n, "the sort's second key buffer");
    cub::DoubleBuffer<uint64_t> k(keys.get(), alt_keys_.get());
    size_t bytes = 0;
    CUDA_CHECK(cub::DeviceRadixSort::SortKeys(nullptr, bytes, k, n, 0, end_bit, stream_));
    temp_.resize(bytes, "the sort's scratch");
    CUDA_CHECK(cub::DeviceRadixSort::SortKeys(temp_.get(), bytes, k, n, 0, end_bit, stream_));
    if (k.Current() != keys.get())
      CUDA_CHECK(cudaMemcpyAsync(keys.get(), k.Current(), size_t(n) * 8, cudaMemcpyDeviceToDevice,
                                 stream_));
  }

  void sort_pairs(Buffer<uint64_t>& keys, Buffer<uint64_t>& values, uint32_t n, int end_bit) {
    if (n < 2) return;
    alt_keys_.resize(n, "the sort's second key buffer");
    alt_values_.resize(n, "the sort's second value buffer");
    cub::DoubleBuffer<uint64_t> k(keys.get(), alt_keys_.get());
    cub::DoubleBuffer<uint64_t> v(values.get(), alt_values_.get());
    size_t bytes = 0;
    CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, bytes, k, v, n, 0, end_bit, stream_));
    temp_.resize(bytes, "the sort's scratch");
    CUDA_CHECK(cub::DeviceRadixSort::SortPairs(temp_.get(), bytes, k, v, n, 0, end_bit, stream_));
    if (k.Current() != keys.get())
      CUDA_CHECK(cudaMemcpyAsync(keys.get(), k.Current(), size_t(n) * 8, cudaMemcpyDeviceToDevice,
                                 stream_));
    if (v.Current() != values.get())
      CUDA_CHECK(cudaMemcpyAsync(values.get(), v.Current(), size_t(n) * 8, cudaMemcpyDeviceToDevice,
                                 stream_));
  }

  // The second buffers and CUB's scratch (queried from CUB for this n).
  uint64_t sort_scratch_bytes(uint32_t n, bool pairs) {
    if (n < 2) return 0;
    size_t bytes = 0;
    cub::DoubleBuffer<uint64_t> k(nullptr, nullptr), v(nullptr, nullptr);
    if (pairs)
      CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, bytes, k, v, n, 0, 64, stream_));
    else
      CUDA_CHECK(cub::DeviceRadixSort::SortKeys(nullptr, bytes, k, n, 0, 64, stream_));
    return uint64_t(n) * (pairs ? 16u : 8u) + bytes;
  }

  // Waits for the stream first (no kernel still reads the old contents); returns once `host` has
  // been read.
  template <class T>
  void upload(Buffer<T>& b, const T* host, size_t count, const char* what) {
    synchronize();
    b.upload(host, count, what);
  }
  template <class T>
  void upload(Buffer<T>& b, const std::vector<T>& host, const char* what) {
    upload(b, host.data(), host.size(), what);
  }
  // Into host memory; returns when the copy is done.
  template <class T>
  void download(const Buffer<T>& b, T* host, size_t count) {
    if (count)
      CUDA_CHECK(
          cudaMemcpyAsync(host, b.get(), count * sizeof(T), cudaMemcpyDeviceToHost, stream_));
    synchronize();
  }
  template <class T>
  void download(const Buffer<T>& b, std::vector<T>& host) {
    host.resize(b.size());
    download(b, host.data(), host.size());
  }

  // The scratch kept between builds (released after each, so the budget sees all of it).
  void release_scratch() {
    alt_keys_.release();
    alt_values_.release();
    temp_.release();
  }

 protected:
  cudaStream_t stream_;
  int block_;

 private:
  DeviceBuffer<uint64_t> alt_keys_, alt_values_;
  DeviceBuffer<uint8_t> temp_;
};

}  // namespace oc
