#include "app/render_plan.h"

#include <algorithm>
#include <sstream>

#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

uint64_t frame_bytes(const FrameSettings& frame) {
  return uint64_t(frame.width) * uint64_t(frame.band_rows()) * 64u;
}

double octree_share_mb(double max_octree_mb, double max_memory_mb, uint64_t mesh_bytes,
                       uint64_t frame_bytes) {
  const double left_mb =
      (max_memory_mb * 1048576.0 - double(mesh_bytes) - double(frame_bytes)) / 1048576.0;
  return std::min(max_octree_mb, left_mb);
}

EstimatorChoice choose_light_estimator(const RenderJob& job, uint64_t leaves) {
  EstimatorChoice c{job.scene.estimator, "as asked"};
  if (!reads_light_cache(job.scene) || job.light_cache_forced) return c;
  const double cache_cost = double(leaves) * std::max<uint32_t>(1, job.scene.light_cache_samples);
  const double shadow_cost = double(job.frame.width) * job.frame.height * job.spp * 10.0;
  if (cache_cost > shadow_cost) {
    std::ostringstream m;
    m << "shadow rays: the light cache (" << leaves << " leaves x " << job.scene.light_cache_samples
      << " samples) would cost more than this render's shadow rays (--light-cache on forces it)";
    c = {LightEstimator::ShadowRays, m.str(), true};
  }
  return c;
}

void check_light_cache(const RenderJob& job, const PlanFacts& facts) {
  if (!reads_light_cache(job.scene)) return;
  // The stratified cache, made at once: a float a leaf, no scratch (render/light_cache_build.h).
  const double cache_bytes = double(facts.leaves) * 4.0;
  const uint32_t samples = std::max<uint32_t>(1, job.scene.light_cache_samples);
  // On the CPU a shadow traversal takes about a microsecond a core: a cache of over 2^32 of them
  // would run for hours (a GPU makes it in seconds). Refused rather than left to seem hung.
  const double traversals = double(facts.leaves) * double(samples);
  if (facts.backend == Backend::Cpu && traversals > 4294967296.0) {
    std::ostringstream m;
    m << "the light cache (" << facts.leaves << " leaves x " << samples
      << " samples = " << traversals << " shadow traversals) would take hours on the CPU "
      << "(about a microsecond each a core); lower cloud.light_cache_samples, use "
         "--light-cache off, or --backend cuda";
    throw Error(m.str());
  }
  const double budget = job.max_memory_mb * 1048576.0;
  if (facts.held_bytes + cache_bytes > budget) {
    std::ostringstream m;
    m << "the light cache (" << facts.leaves << " leaves x " << samples << " samples) needs "
      << mib_text(cache_bytes) << ", more than the "
      << mib_text(std::max(0.0, budget - facts.held_bytes)) << " that --max-memory-mb "
      << job.max_memory_mb
      << " leaves after the mesh, the octree and the images (lower cloud.light_cache_samples or "
         "use --light-cache off)";
    throw Error(m.str());
  }
}

void check_backend_memory(const BackendMemory& need, const RenderJob& job, const PlanFacts& facts) {
  if (!facts.device) return;
  if (double(need.octree) > job.build.max_octree_mb * 1048576.0)
    throw Error("the octree's GPU copy needs " + mib_text(double(need.octree)) +
                ", over the octree memory budget of " +
                mib_text(job.build.max_octree_mb * 1048576.0) +
                " (raise --max-octree-mb or coarsen --res)");
  if (need.total() > facts.device_free)
    throw Error("the render needs " + mib_text(double(need.total())) + " of GPU memory (octree " +
                mib_text(double(need.octree)) + ", image " + mib_text(double(need.film)) +
                ", light cache " + mib_text(double(need.light_cache)) + "), more than the " +
                mib_text(double(facts.device_free)) + " free on " + facts.device_name +
                " (coarsen --res, use --tile, or --backend cpu)");
}

uint32_t samples_per_pass(Backend backend, int width, int height) {
  const double image_pixels = double(width) * height;
  return backend == Backend::Cuda
             ? std::max<uint32_t>(1, uint32_t(std::min(64.0, 4e7 / image_pixels)))
             : std::max<uint32_t>(1, uint32_t(std::min(16.0, 2e5 / image_pixels)));
}

}  // namespace oc
