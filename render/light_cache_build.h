// Builds the exact per-leaf light cache (render/kernels.h, LightCachePartialKernel) over a Device
// policy (render/backend_renderer.h: the CPU's TBB or CUDA launches). The host drives the steps
// (chunks of the cache's light samples); between steps it reports progress and honours a cancel
// flag. Host code only.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <string>

#include "base/check.h"
#include "render/kernels.h"

namespace oc {

struct LightCacheControl {
  const std::atomic<bool>* cancel = nullptr;  // set by another thread: the build gives up
  std::function<void(float)> progress;        // fraction done, 0..1 (called on the build's thread)
  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
  void report(float f) const {
    if (progress) progress(f);
  }
};

// What a build did, in words (light samples a leaf), for logs and the viewer's status.
struct LightCacheReport {
  std::string note;
};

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
    report.note = "exact, " + std::to_string(std::max<uint32_t>(1, p.scene.light_cache_samples)) +
                  " light samples a leaf";
    return exact(p, leaf_codes, cache, ctl);
  }

  // Device bytes a build of this scene needs beyond the cache: the exact cache's partial sums
  // (a float per leaf and chunk of 64 light samples).
  static double scratch_bytes(const OctreeHeader& h, const Scene& s) {
    const uint32_t k = std::max<uint32_t>(1, s.light_cache_samples);
    return double(h.leaf_count) * 4.0 * double(light_cache_chunks(k));
  }

 private:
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
      dev_.for_each(count, LightCachePartialKernel{p, leaf_codes, partial_.get(), first},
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
};

}  // namespace oc
