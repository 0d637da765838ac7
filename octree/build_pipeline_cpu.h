// The octree pipeline (octree/build_pipeline.h) on the CPU: host memory, TBB's parallel-for and
// parallel sorts, sequential scans. Runs here what the CUDA executor runs on the GPU, so the
// CPU test proves the pipeline equal to the CPU builder byte for byte without a GPU.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "octree/build_pipeline.h"

namespace oc {

template <class T>
class PipelineHostBuffer {
 public:
  void resize(size_t count, const char*) { v_.resize(count); }
  void release() { std::vector<T>().swap(v_); }
  T* get() const { return const_cast<T*>(v_.data()); }
  size_t size() const { return v_.size(); }
  void swap(PipelineHostBuffer& o) noexcept { v_.swap(o.v_); }

 private:
  std::vector<T> v_;
};

class CpuBuildExec {
 public:
  template <class T>
  using Buffer = PipelineHostBuffer<T>;

  template <class Kernel>
  void for_each(uint32_t n, const Kernel& k, const char* what) {
    (void)what;
    parallel_ranges(n, [&](uint32_t b, uint32_t e) {
      for (uint32_t i = b; i < e; ++i) k(i);
    });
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
  template <class T>
  void upload(Buffer<T>& b, const T* host, size_t count, const char* what) {
    b.resize(count, what);
    std::copy(host, host + count, b.get());
  }
  template <class T>
  void download(const Buffer<T>& b, T* host, size_t count) {
    std::copy(b.get(), b.get() + count, host);
  }

 private:
  // f(begin, end) over [0, n) in parallel chunks.
  void parallel_ranges(uint32_t n, const std::function<void(uint32_t, uint32_t)>& f);
};

// The pipeline on the CPU into a host Octree (build_seconds set): the same result as
// build_octree(mesh, opt).
Octree build_octree_pipeline_cpu(const Mesh& mesh, const BuildOptions& opt);

}  // namespace oc
