// Builds the per-leaf light cache (render/kernels.h) over a Device policy
// (render/backend_renderer.h: the CPU's TBB or CUDA launches): the stratified cache
// (LightCacheKernel, what renders use) or the exact one (LightCachePartialKernel: independent
// random light samples; the reference the stratified cache's error is measured against). The
// host drives the steps (runs of leaves, or chunks of the exact cache's samples); between steps
// it reports progress and honours a cancel flag. Progressive (the viewer's builder thread): the
// stratified cache is made with 1, 4, 16, ... points a leaf and then all of them, each level
// handed out as it is done; the last has the very bits of a cache made at once. Host code only.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "base/check.h"
#include "render/kernels.h"

namespace oc {

struct LightCacheControl {
  LightCacheMethod method = LightCacheMethod::Stratified;
  const std::atomic<bool>* cancel = nullptr;  // set by another thread: the build gives up
  std::function<void(float)> progress;        // fraction done, 0..1 (called on the build's thread)
  // Progressive (stratified only): called with the points a leaf so far after each level but the
  // last; the cache then holds that level's values. Null: one level, all the points.
  std::function<void(uint32_t)> level_done;
  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
  void report(float f) const {
    if (progress) progress(f);
  }
};

// What a build did, in words (light samples a leaf), for logs and the viewer's status.
struct LightCacheReport {
  std::string note;
};

// The points a leaf of each level of a progressive cache of `samples` points: 1, 4, 16, ...
// (powers of 4 under samples), then samples.
inline std::vector<uint32_t> light_cache_levels(uint32_t samples) {
  std::vector<uint32_t> levels;
  for (uint32_t k = 1; k < samples; k *= 4) levels.push_back(k);
  levels.push_back(std::max<uint32_t>(1, samples));
  return levels;
}

template <class Device>
class LightCacheBuilder {
 public:
  template <class T>
  using Buffer = typename Device::template Buffer<T>;

  explicit LightCacheBuilder(Device& dev) : dev_(dev) {}

  // Fills `cache` (the device's memory, leaf_count floats) for p.scene and p.seed; p.light_cache
  // must be null. Returns false when cancelled (the cache is then incomplete).
  bool build(const RenderParams& p, const uint64_t* leaf_codes, float* cache,
             const LightCacheControl& ctl, LightCacheReport& report) {
    OC_CHECK(p.light_cache == nullptr);
    if (p.tree.header.leaf_count == 0) return true;
    const uint32_t samples = std::max<uint32_t>(1, p.scene.light_cache_samples);
    const std::string k = std::to_string(samples);
    if (ctl.method == LightCacheMethod::Exact) {
      report.note = "exact: " + k + " light samples a leaf (random)";
      return exact(p, leaf_codes, cache, ctl);
    }
    report.note = "stratified: " + k + " light samples a leaf";
    return stratified(p, leaf_codes, cache, ctl, samples);
  }

 private:
  bool stratified(const RenderParams& p, const uint64_t* leaf_codes, float* cache,
                  const LightCacheControl& ctl, uint32_t samples) {
    const uint32_t leaves = p.tree.header.leaf_count;
    const std::vector<uint32_t> levels =
        ctl.level_done ? light_cache_levels(samples) : std::vector<uint32_t>{samples};
    double* sums = nullptr;
    if (levels.size() > 1) {
      sums_.resize(leaves, "the light cache's running sums");
      sums = sums_.get();
    }
    // Steps of leaves: progress and cancel points, about 2^16 traversals on the CPU (some
    // hundredths of a second: a cancel is seen at once; at least 32 leaves, so that no thread
    // waits long at a step's end), all the leaves at once on a GPU (one launch a level).
    // Progress counts traced points: level l costs (k_l - k_{l-1}) points a leaf.
    const double total = double(samples) * double(leaves);
    uint32_t k_begin = 0;
    for (size_t l = 0; l < levels.size(); ++l) {
      const uint32_t k_end = levels[l];
      const uint32_t step =
          Device::kHostMemory ? std::max<uint32_t>(32, (1u << 16) / (k_end - k_begin)) : leaves;
      for (uint32_t first = 0; first < leaves; first += step) {
        if (ctl.cancelled()) return false;
        const uint32_t count = std::min<uint32_t>(step, leaves - first);
        if (p.density)
          dev_.for_each(count,
                        LightCacheKernel<true>{p, leaf_codes, sums, cache, first, k_begin, k_end},
                        "light cache");
        else
          dev_.for_each(count,
                        LightCacheKernel<false>{p, leaf_codes, sums, cache, first, k_begin, k_end},
                        "light cache");
        dev_.synchronize();
        ctl.report(
            float((double(k_begin) * leaves + double(k_end - k_begin) * (first + count)) / total));
      }
      if (l + 1 < levels.size()) ctl.level_done(k_end);
      k_begin = k_end;
    }
    return true;
  }

  bool exact(const RenderParams& p, const uint64_t* leaf_codes, float* cache,
             const LightCacheControl& ctl) {
    const uint32_t samples = std::max<uint32_t>(1, p.scene.light_cache_samples);
    const size_t n_partial = size_t(p.tree.header.leaf_count) * light_cache_chunks(samples);
    if (n_partial > 0xffffffffull)
      throw Error(
          "light cache: too many leaves x samples for one launch (lower light_cache_samples)");
    partial_.resize(n_partial, "the light cache's partial sums");
    // Steps of chunks of 64 samples: progress and cancel points, 2^12 chunks (about 0.1 s) on
    // the CPU, 2^18 on a GPU so that its launches stay large.
    const uint32_t step = Device::kHostMemory ? 1u << 12 : 1u << 18;
    for (uint32_t first = 0; first < uint32_t(n_partial); first += step) {
      if (ctl.cancelled()) return false;
      const uint32_t count = std::min<uint32_t>(step, uint32_t(n_partial) - first);
      if (p.density)
        dev_.for_each(count, LightCachePartialKernel<true>{p, leaf_codes, partial_.get(), first},
                      "light cache");
      else
        dev_.for_each(count, LightCachePartialKernel<false>{p, leaf_codes, partial_.get(), first},
                      "light cache");
      dev_.synchronize();
      ctl.report(float(double(first + count) / double(n_partial)));
    }
    dev_.for_each(p.tree.header.leaf_count, LightCacheReduceKernel{partial_.get(), samples, cache},
                  "light cache reduction");
    dev_.synchronize();
    return true;
  }

  Device& dev_;
  Buffer<float> partial_;  // the exact cache's partial sums (the device's memory)
  Buffer<double> sums_;    // the progressive stratified cache's running sums (the device's)
};

}  // namespace oc
