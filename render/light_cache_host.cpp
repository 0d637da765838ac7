#include "render/light_cache_host.h"

#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "render/cpu_device.h"

namespace oc {

std::optional<std::vector<float>> compute_light_cache_on_cpu(const Octree& tree, const Scene& scene,
                                                             uint32_t seed,
                                                             const LightCacheControl& ctl,
                                                             LightCacheReport& report,
                                                             const LightCacheLevelSink& on_level) {
  CpuDevice dev;
  LightCacheBuilder<CpuDevice> builder(dev);
  FrameSettings frame;
  frame.seed = seed;
  RenderParams p = make_render_params(tree.view(), nullptr, nullptr,
                                      tree.density.empty() ? nullptr : tree.density.data(), scene,
                                      Camera{}, frame);
  p.light_cache = nullptr;
  std::vector<float> cache(tree.header.leaf_count, 0.0f);
  LightCacheControl control = ctl;
  if (on_level) control.level_done = [&](uint32_t samples) { on_level(cache, samples); };
  // The build runs in its own arena of all cores but one: its TBB tasks never mix with the
  // renderer's (a render pass waiting in parallel_for cannot pick up a chunk of the cache), and a
  // core stays free for the render. The numbers do not depend on the thread count (each
  // leaf's sum is its own, in a fixed order).
  tbb::task_arena arena(std::max(1, tbb::info::default_concurrency() - 1));
  bool done = false;
  arena.execute(
      [&] { done = builder.build(p, tree.leaf_codes.data(), cache.data(), control, report); });
  if (!done) return std::nullopt;
  return cache;
}

}  // namespace oc
