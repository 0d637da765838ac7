// The light cache computed off the renderer, on the calling thread with the CPU kernels (TBB):
// the viewer's builder thread makes the next cache while the renderer keeps drawing (it renders
// with shadow rays meanwhile, render/renderer.h). The same kernels and the same numbers as the
// renderer's own build for the same octree, scene and seed. Host memory.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "octree/octree.h"
#include "render/light_cache_build.h"
#include "render/scene.h"

namespace oc {

// One float per leaf (units 1 / world length^2), or nothing when ctl's cancel flag was raised.
// on_level (not null: progressive, render/light_cache_build.h): called on this thread with each
// level's cache but the last and its points a leaf.
using LightCacheLevelSink = std::function<void(const std::vector<float>& cache, uint32_t samples)>;
std::optional<std::vector<float>> compute_light_cache_on_cpu(
    const Octree& tree, const Scene& scene, uint32_t seed, const LightCacheControl& ctl,
    LightCacheReport& report, const LightCacheLevelSink& on_level = nullptr);

}  // namespace oc
