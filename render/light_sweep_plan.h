// Host side of the swept light cache (render/light_cache_sweep.h): the per-octree index (the
// leaves' bounding box, its occupancy bits, the leaves sorted along each axis) and the per-scene
// plan (the sweep's axis and side, the K shared light points). Host memory, host code.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/vec3.h"
#include "octree/octree.h"
#include "render/scene.h"

namespace oc {

struct LightSweepIndex {
  int32_t lo[3] = {0, 0, 0};        // the leaves' lowest cell, root cell coordinates
  int32_t n[3] = {0, 0, 0};         // the box's size in cells (0 without leaves)
  std::vector<uint32_t> occupancy;  // bit (z * n[1] + y) * n[0] + x, box-relative cells
  // order[a]: leaf indices sorted by their cell coordinate along axis a (ties in leaf order);
  // the leaves of box layer l are order[a][begin[a][l] .. begin[a][l + 1]).
  std::vector<uint32_t> order[3];
  std::vector<uint32_t> begin[3];
};

// O(leaves + box cells / 32); throws oc::Error when the box's bits would not fit 32-bit words.
LightSweepIndex make_light_sweep_index(const std::vector<uint64_t>& leaf_codes);

struct LightSweepPlan {
  bool usable = false;
  std::string why_not;  // when not usable: why the exact cache is built instead
  uint32_t axis = 1;
  int32_t side = 1;
  float max_slope = 0.0f;         // lateral cells per layer, the steepest segment
  std::vector<Vec3> light_world;  // the K shared light points, world units
  std::vector<Vec3> light_cell;   // the same, box-relative cell units, components (a, u, v)
};

// The K = light_cache_samples shared points, stratified in the sphere's z (uniform area in
// every stratum) from the seed; the axis along which every point lies beyond the box with the
// smallest lateral slope (at most kMaxSweepSlope).
LightSweepPlan plan_light_sweep(const Scene& scene, const OctreeHeader& header,
                                const LightSweepIndex& index, uint32_t seed);

}  // namespace oc
