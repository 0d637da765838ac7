// Kernels written once: functors with an OC_HD operator()(index), run by the CPU backend's
// parallel-for or by a CUDA launch (octree/cuda/launch.cuh).
#pragma once

#include <cstdint>

#include "octree/morton.h"
#include "render/film.h"
#include "render/integrator.h"
#include "render/light_cache_method.h"

namespace oc {

// Adds `samples` samples to every pixel of the film (render/film.h): the beauty of cloud model
// M, or (M unused) the AOVs. One compiled kernel each, so the opacity model's beauty kernel carries
// no register of the physical medium or of the AOVs; with_render_pass_kernel picks the frame's.
// The beauty kinds come in pairs, a mesh's and a volume model's (its densities, a template
// parameter of the integrator: render/integrator.h, leaf_extinction), each its own kernel.
// The opacity model's come in two more pairs, by where the leaves' light comes from (the light
// cache, or shadow rays: render/integrator.h, LeafLight), so that the cache's kernels carry none
// of the nested shadow traversal.
enum class PassKind {
  OpacityBeauty,
  PhysicalBeauty,
  Aov,
  OpacityBeautyGrid,
  PhysicalBeautyGrid,
  OpacityBeautyCached,
  OpacityBeautyGridCached
};

template <PassKind K>
struct RenderPassKernel {
  RenderParams params;
  FilmView film;          // host or device memory, as the backend
  uint32_t first_sample;  // samples already in the film
  uint32_t samples;       // samples to add this pass
  OC_HD void operator()(uint32_t pixel) const {
    const int w = params.camera.width;
    const uint32_t image_pixel = pixel + params.pixel_offset;  // film pixel -> image pixel
    const int i = int(image_pixel % uint32_t(w)), j = int(image_pixel / uint32_t(w));
    double pass[kFilmSlots] = {0.0, 0.0, 0.0, 0.0};
    for (uint32_t s = 0; s < samples; ++s) {
      const uint32_t n = params.sample_offset + first_sample + s;
      constexpr CloudModel kOpacity = CloudModel::OpacityPerLeaf;
      if constexpr (K == PassKind::OpacityBeauty)
        accumulate_sample(
            pass, beauty_sample_for<kOpacity, false, LeafLight::ShadowRays>(params, i, j, n));
      else if constexpr (K == PassKind::OpacityBeautyCached)
        accumulate_sample(pass,
                          beauty_sample_for<kOpacity, false, LeafLight::Cache>(params, i, j, n));
      else if constexpr (K == PassKind::PhysicalBeauty)
        accumulate_sample(pass, beauty_sample_for<CloudModel::Physical, false>(params, i, j, n));
      else if constexpr (K == PassKind::OpacityBeautyGrid)
        accumulate_sample(
            pass, beauty_sample_for<kOpacity, true, LeafLight::ShadowRays>(params, i, j, n));
      else if constexpr (K == PassKind::OpacityBeautyGridCached)
        accumulate_sample(pass,
                          beauty_sample_for<kOpacity, true, LeafLight::Cache>(params, i, j, n));
      else if constexpr (K == PassKind::PhysicalBeautyGrid)
        accumulate_sample(pass, beauty_sample_for<CloudModel::Physical, true>(params, i, j, n));
      else
        accumulate_sample(pass, render_aov(params, path_begin(params, i, j, n).ray));
    }
    double* a = film.pixel(pixel);
    for (uint32_t c = 0; c < kFilmSlots; ++c) a[c] += pass[c];
  }
};

// Calls launch(kernel) with the render-pass kernel of the frame (AOV, or the beauty of the
// scene's cloud model). Host code.
template <class Launch>
void with_render_pass_kernel(const RenderParams& p, const FilmView& film, uint32_t first,
                             uint32_t samples, Launch&& launch) {
  if (p.aov != Aov::Beauty)
    launch(RenderPassKernel<PassKind::Aov>{p, film, first, samples});
  else if (p.scene.model == CloudModel::Physical && p.density)
    launch(RenderPassKernel<PassKind::PhysicalBeautyGrid>{p, film, first, samples});
  else if (p.scene.model == CloudModel::Physical)
    launch(RenderPassKernel<PassKind::PhysicalBeauty>{p, film, first, samples});
  else if (p.density && p.light_cache)
    launch(RenderPassKernel<PassKind::OpacityBeautyGridCached>{p, film, first, samples});
  else if (p.density)
    launch(RenderPassKernel<PassKind::OpacityBeautyGrid>{p, film, first, samples});
  else if (p.light_cache)
    launch(RenderPassKernel<PassKind::OpacityBeautyCached>{p, film, first, samples});
  else
    launch(RenderPassKernel<PassKind::OpacityBeauty>{p, film, first, samples});
}

// The exact per-leaf light cache: the mean over light_cache_samples points y on the light's sphere
// of T(x, y) / |y - x|^2 from the leaf's centre x, i.e. exactly the factor the shadow-ray estimator
// draws one sample of per voxel (transmittance times the 1/d^2 fall-off). The cached estimator
// therefore has the same expectation; its only error is the cache's own Monte Carlo error,
// frozen per leaf, which falls as 1/sqrt(light_cache_samples).
//
// Two kernels, so the work spreads over leaves x chunks of kLightCacheChunk samples and the sum
// is still deterministic (fixed order, same on both backends): partial sums, then a reduction.
constexpr uint32_t kLightCacheChunk = 64;

OC_HD OC_INLINE uint32_t light_cache_chunks(uint32_t samples) {
  return (samples + kLightCacheChunk - 1) / kLightCacheChunk;
}

// G: a volume model's densities (render/integrator.h, leaf_extinction), one kernel each.
template <bool G>
struct LightCachePartialKernel {
  RenderParams params;         // params.light_cache must be null here
  const uint64_t* leaf_codes;  // Morton code per leaf
  float* partial;              // leaves * chunks floats: sum of T / d^2 over the chunk's samples
  uint32_t first = 0;          // this launch computes partial[first + i]
  OC_HD void operator()(uint32_t i) const {
    const uint32_t index = first + i;
    const uint32_t samples =
        params.scene.light_cache_samples > 0 ? params.scene.light_cache_samples : 1;
    const uint32_t chunks = light_cache_chunks(samples);
    const uint32_t leaf = index / chunks, chunk = index % chunks;
    uint32_t cell[3];
    morton_decode(leaf_codes[leaf], cell[0], cell[1], cell[2]);
    const Vec3 x = leaf_center(params.tree.header, cell);
    Rng rng = Rng::for_sample(params.seed ^ 0x5bd1e995u, leaf, 0x80000000u + chunk);
    const uint32_t begin = chunk * kLightCacheChunk;
    const uint32_t end = begin + kLightCacheChunk < samples ? begin + kLightCacheChunk : samples;
    float sum = 0.0f;
    for (uint32_t k = begin; k < end; ++k) {
      const Vec3 y = sample_light(params.scene, rng);
      const Vec3 to_light = y - x;
      sum += shadow_transmittance_for<CloudModel::OpacityPerLeaf, G>(params, x, y, leaf) /
             dot(to_light, to_light);
    }
    partial[index] = sum;
  }
};

struct LightCacheReduceKernel {
  const float* partial;
  uint32_t samples;
  float* cache;  // one float per leaf, units 1 / world length^2
  OC_HD void operator()(uint32_t leaf) const {
    const uint32_t chunks = light_cache_chunks(samples);
    double sum = 0.0;
    for (uint32_t c = 0; c < chunks; ++c) sum += double(partial[size_t(leaf) * chunks + c]);
    cache[leaf] = float(sum / double(samples));
  }
};

// The stratified light cache, one leaf per call: the same mean of T(x, y) / |y - x|^2 over
// light_cache_samples points y of the light's sphere, the points from render/light_points.h
// (each uniform, so the same expectation as the shadow-ray estimator; stratified together, so
// about half the exact cache's error at the same samples: BENCHMARKS.md, "Light cache").
// Progressive: a call adds the points [k_begin, k_end) to the leaf's running sum (sums, when not
// null) and writes the mean over the first k_end; the running sum is a double added in point
// order, so a cache made in steps 1, 4, 16, ..., K has the very bits of one made at once.
// Traversals stop under kLightCacheCutoff (render/light_cache_method.h).
template <bool G>
struct LightCacheKernel {
  RenderParams params;         // params.light_cache must be null here
  const uint64_t* leaf_codes;  // Morton code per leaf
  double* sums;                // one per leaf: the sum of T / d^2 over points [0, k_begin), or null
  float* cache;                // one float per leaf, units 1 / world length^2
  uint32_t first_leaf = 0;     // this launch computes leaves first_leaf + i
  uint32_t k_begin = 0, k_end = 1;
  OC_HD void operator()(uint32_t i) const {
    const uint32_t leaf = first_leaf + i;
    const Scene& s = params.scene;
    uint32_t cell[3];
    morton_decode(leaf_codes[leaf], cell[0], cell[1], cell[2]);
    const Vec3 x = leaf_center(params.tree.header, cell);
    Rng rng = Rng::for_sample(params.seed ^ 0x2c1b3c6du, leaf, 0x80000000u);
    const uint32_t shift1 = rng.next_u32(), shift2 = rng.next_u32();
    double sum = sums && k_begin > 0 ? sums[leaf] : 0.0;
    for (uint32_t k = k_begin; k < k_end; ++k) {
      const Vec3 y = light_point(s.light_position, s.light_radius, k, shift1, shift2);
      const Vec3 to_light = y - x;
      const float t = shadow_transmittance_for<CloudModel::OpacityPerLeaf, G>(params, x, y, leaf,
                                                                              kLightCacheCutoff);
      sum += double(t / dot(to_light, to_light));
    }
    if (sums) sums[leaf] = sum;
    cache[leaf] = float(sum / double(k_end));
  }
};

// Primary-ray traversal only, for throughput figures: steps[pixel] = loop steps of the
// traversal of the pixel-centre ray through the whole octree (pixel: of the film).
struct PrimaryStepsKernel {
  RenderParams params;
  uint32_t* steps;
  OC_HD void operator()(uint32_t pixel) const {
    const int w = params.camera.width;
    const uint32_t q = pixel + params.pixel_offset;
    const Ray ray =
        camera_ray(params.camera, int(q % uint32_t(w)), int(q / uint32_t(w)), 0.5f, 0.5f);
    CountVisitor v;
    const TraversalResult r = traverse(params.tree, ray, 0.0f, oc_inf(), v);
    steps[pixel] = r.steps + (v.count > 1e30f ? 1u : 0u);  // keep the visitor's work alive
  }
};

}  // namespace oc
