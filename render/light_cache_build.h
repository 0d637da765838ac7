// Builds the per-leaf light cache over a Device policy (render/backend_renderer.h: the CPU's TBB
// or CUDA launches), by either method of Scene::light_cache_method: the sweep
// (render/light_cache_sweep.h) or the exact cache (render/kernels.h, LightCachePartialKernel).
// The host drives the steps (a layer of the sweep, a chunk of the exact cache's samples); between
// steps it reports progress and honours a cancel flag. Host code only.
#pragma once

#include <algorithm>
#include <atomic>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "base/check.h"
#include "render/kernels.h"
#include "render/light_cache_sweep.h"
#include "render/light_sweep_plan.h"

namespace oc {

struct LightCacheControl {
  const std::atomic<bool>* cancel = nullptr;  // set by another thread: the build gives up
  std::function<void(float)> progress;        // fraction done, 0..1 (called on the build's thread)
  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
  void report(float f) const {
    if (progress) progress(f);
  }
};

// What a build did: the method used (the sweep falls back to the exact cache when the light is
// inside or beside the leaves' box) and why.
struct LightCacheReport {
  LightCacheMethod method = LightCacheMethod::Exact;
  std::string note;
};

template <class Device>
class LightCacheBuilder {
 public:
  template <class T>
  using Buffer = typename Device::template Buffer<T>;

  explicit LightCacheBuilder(Device& dev) : dev_(dev) {}

  // The sweep's index of this octree (host work O(leaves), one upload). The caller keeps the
  // leaf codes in the device's memory (they are passed to build()).
  void set_octree(const Octree& tree) {
    LightSweepIndex index = make_light_sweep_index(tree.leaf_codes);
    Buffer<uint32_t> occupancy, order[3];
    dev_.upload(occupancy, index.occupancy, "the light sweep's occupancy bits");
    for (int a = 0; a < 3; ++a) dev_.upload(order[a], index.order[a], "the light sweep's order");
    dev_.synchronize();
    occupancy_.swap(occupancy);
    for (int a = 0; a < 3; ++a) order_[a].swap(order[a]);
    index.occupancy.clear();
    for (auto& o : index.order) o.clear();  // the device copies are what the kernels read
    index_ = std::move(index);
  }

  // Fills `cache` (the device's memory, leaf_count floats) for p.scene and p.seed; p.light_cache
  // must be null. Returns false when cancelled (the cache is then incomplete).
  bool build(const RenderParams& p, const uint64_t* leaf_codes, float* cache,
             const LightCacheControl& ctl, LightCacheReport& report) {
    OC_CHECK(p.light_cache == nullptr);
    if (p.tree.header.leaf_count == 0) return true;
    if (p.scene.light_cache_method == LightCacheMethod::Sweep) {
      LightSweepPlan plan = plan_light_sweep(p.scene, p.tree.header, index_, p.seed);
      if (plan.usable) {
        report.method = LightCacheMethod::Sweep;
        report.note = "swept along axis " + std::to_string(plan.axis);
        return sweep(p, plan, leaf_codes, cache, ctl);
      }
      report.note = "exact: " + plan.why_not;
    } else {
      report.note = "exact, as asked";
    }
    report.method = LightCacheMethod::Exact;
    return exact(p, leaf_codes, cache, ctl);
  }

  // Device bytes a build of this scene needs beyond the index (the sweep's two layers of G per
  // light point, or the exact cache's partial sums).
  static double scratch_bytes(const OctreeHeader& h, const LightSweepIndex& idx, const Scene& s) {
    const double k = double(std::max<uint32_t>(1, s.light_cache_samples));
    if (s.light_cache_method == LightCacheMethod::Sweep) {
      double plane = 0;
      for (int a = 0; a < 3; ++a)
        plane = std::max(plane, double(idx.n[(a + 1) % 3] + 2) * double(idx.n[(a + 2) % 3] + 2));
      return 2.0 * k * plane * 4.0 + k * 24.0;
    }
    return double(h.leaf_count) * 4.0 * double(light_cache_chunks(uint32_t(k)));
  }

 private:
  bool sweep(const RenderParams& p, const LightSweepPlan& plan, const uint64_t* leaf_codes,
             float* cache, const LightCacheControl& ctl) {
    const uint32_t a = plan.axis, u = (a + 1) % 3, v = (a + 2) % 3;
    const uint32_t k = uint32_t(plan.light_world.size());
    dev_.upload(light_cell_, plan.light_cell, "the light points (cells)");
    dev_.upload(light_world_, plan.light_world, "the light points");
    LightSweep s;
    for (int i = 0; i < 3; ++i) s.grid.lo[i] = index_.lo[i], s.grid.n[i] = index_.n[i];
    s.grid.occupancy = occupancy_.get();
    s.axis = a;
    s.side = plan.side;
    s.nu = index_.n[u] + 2;
    s.nv = index_.n[v] + 2;
    s.points = k;
    s.light_cell = light_cell_.get();
    s.light_world = light_world_.get();
    s.one_minus_alpha = 1.0f - p.scene.alpha;
    s.set_axes();
    const size_t plane = size_t(s.nu) * size_t(s.nv);
    if (plane * k > 0xffffffffull)
      throw Error("light cache: too many light samples for the sweep's layers (lower them)");
    for (auto& l : layers_) l.resize(plane * k, "the light sweep's layers");
    const std::vector<uint32_t>& begin = index_.begin[a];
    const int32_t n = index_.n[a];
    const float* face = nullptr;  // F of the current layer's face toward the light
    int cur = 0;
    for (int32_t step = 0; step < n; ++step) {
      if (ctl.cancelled()) return false;
      const int32_t layer = plan.side > 0 ? n - 1 - step : step;
      const uint32_t first = begin[size_t(layer)], count = begin[size_t(layer) + 1] - first;
      if (count > 0)
        dev_.for_each(count,
                      LightSweepLeafKernel{s, p.tree.header, p.scene, face, order_[a].get(), first,
                                           leaf_codes, cache},
                      "light sweep (leaves)");
      if (step + 1 < n) {
        dev_.for_each(uint32_t(plane), LightSweepLayerKernel{s, face, layers_[cur].get(), layer},
                      "light sweep (layer)");
        face = layers_[cur].get();
        cur ^= 1;
      }
      ctl.report(float(step + 1) / float(n));
    }
    dev_.synchronize();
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
  LightSweepIndex index_;  // box, per-layer offsets (host); occupancy and order live on the device
  Buffer<uint32_t> occupancy_, order_[3];
  Buffer<float> layers_[2], partial_;
  Buffer<Vec3> light_cell_, light_world_;
};

}  // namespace oc
