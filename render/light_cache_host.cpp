#include "render/light_cache_host.h"

#include "render/cpu_device.h"

namespace oc {

std::optional<std::vector<float>> compute_light_cache_on_cpu(const Octree& tree, const Scene& scene,
                                                             uint32_t seed,
                                                             const LightCacheControl& ctl,
                                                             LightCacheReport& report) {
  CpuDevice dev;
  LightCacheBuilder<CpuDevice> builder(dev);
  builder.set_octree(tree);
  FrameSettings frame;
  frame.seed = seed;
  RenderParams p = make_render_params(tree.view(), nullptr, nullptr, scene, Camera{}, frame);
  p.light_cache = nullptr;
  std::vector<float> cache(tree.header.leaf_count, 0.0f);
  if (!builder.build(p, tree.leaf_codes.data(), cache.data(), ctl, report)) return std::nullopt;
  return cache;
}

}  // namespace oc
