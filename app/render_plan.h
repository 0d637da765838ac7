// What a render will do, decided before it starts, from the job and the facts known once the
// octree is built: the light estimator (with the reason when it is not the one asked for), the
// refusals (a CPU light cache that would take hours, a cache or a GPU copy over its budget) and
// the pass schedule. Plain functions, tested without the binary (tests/unit/test_render_plan.cpp);
// `octocloud render` follows them, and the viewer shares the memory budget's split
// (octree_share_mb). The viewer chooses the estimator explicitly (L, the panel) and its hand-off
// sets keep_light_cache, so a handed-off render keeps the viewer's estimator. Host code.
#pragma once

#include <cstdint>
#include <string>

#include "app/render_job.h"

namespace oc {

// What the render's image buffers cost: the accumulation (float4 a pixel) and the read-back and
// PNG copies, on the host and for CUDA on the device; of the film's band of rows.
uint64_t frame_bytes(const FrameSettings& frame);

// The octree's share of the memory budget: what `max_memory_mb` leaves after the mesh (with its
// normalised copy, mesh_budget_bytes) and the image buffers, at most `max_octree_mb`; MiB, <= 0
// when nothing is left.
double octree_share_mb(double max_octree_mb, double max_memory_mb, uint64_t mesh_bytes,
                       uint64_t frame_bytes);

// The light estimator a render uses. A cache costs leaves x samples shadow traversals up front,
// shadow rays about ten traversals a path per sample: where the cache would cost more than the
// whole render's shadow rays (a fine resolution, a small image), shadow rays give the same
// expectation for less and are used unless keep_light_cache (--light-cache on) insists.
struct EstimatorChoice {
  LightEstimator estimator;
  std::string reason;    // "as asked", or why shadow rays are used instead
  bool changed = false;  // shadow rays instead of the cache asked for
};
EstimatorChoice choose_light_estimator(const RenderJob& job, uint64_t leaves);

// What the render holds besides the backend's buffers (bytes): the mesh, the octree (host or
// device, with its coverage) and the image buffers.
struct PlanFacts {
  Backend backend = Backend::Cpu;
  uint64_t leaves = 0;
  double held_bytes = 0;  // mesh + octree + coverage + images, against --max-memory-mb
  // The backend's own memory (a GPU): its free bytes and name; device false on the CPU.
  bool device = false;
  uint64_t device_free = 0;
  std::string device_name;
};

// Throws oc::Error when a light cache the scene reads (after choose_light_estimator) would take
// hours on the CPU (over 2^32 shadow traversals) or does not fit what --max-memory-mb leaves.
void check_light_cache(const RenderJob& job, const PlanFacts& facts);
// Throws oc::Error when the backend's buffers (backend_memory) do not fit: a GPU copy of the
// octree over --max-octree-mb, or the whole over the device's free memory.
void check_backend_memory(const BackendMemory& need, const RenderJob& job, const PlanFacts& facts);

// Samples a pixel each render_pass adds: a bounded pass (progress, interrupts, checkpoints),
// from the whole image's size, not a tile's, so that every part of a split render sums its
// samples as the whole render would (the CPU adds a pass's sum to the film at once).
uint32_t samples_per_pass(Backend backend, int width, int height);

}  // namespace oc
