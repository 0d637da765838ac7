#include "render/light_sweep_plan.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "base/check.h"
#include "base/rng.h"
#include "octree/morton.h"
#include "render/light_cache_sweep.h"

namespace oc {

LightSweepIndex make_light_sweep_index(const std::vector<uint64_t>& leaf_codes) {
  LightSweepIndex idx;
  if (leaf_codes.empty()) return idx;
  std::vector<uint32_t> cells(leaf_codes.size() * 3);
  uint32_t lo[3] = {~0u, ~0u, ~0u}, hi[3] = {0, 0, 0};
  for (size_t i = 0; i < leaf_codes.size(); ++i) {
    uint32_t* c = &cells[3 * i];
    morton_decode(leaf_codes[i], c[0], c[1], c[2]);
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], c[a]), hi[a] = std::max(hi[a], c[a]);
  }
  uint64_t bits = 1;
  for (int a = 0; a < 3; ++a) {
    idx.lo[a] = int32_t(lo[a]);
    idx.n[a] = int32_t(hi[a] - lo[a] + 1);
    bits *= uint64_t(idx.n[a]);
  }
  if (bits / 32 + 1 > 0xffffffffull)
    throw Error("light cache: the leaves' bounding box is too large for the sweep's bits");
  idx.occupancy.assign(size_t(bits / 32 + 1), 0u);
  for (size_t i = 0; i < leaf_codes.size(); ++i) {
    const uint32_t* c = &cells[3 * i];
    const uint64_t b = (uint64_t(c[2] - lo[2]) * uint64_t(idx.n[1]) + uint64_t(c[1] - lo[1])) *
                           uint64_t(idx.n[0]) +
                       uint64_t(c[0] - lo[0]);
    idx.occupancy[b >> 5] |= 1u << (b & 31u);
  }
  // Counting sort per axis: stable, so ties keep the leaves' Morton order.
  for (int a = 0; a < 3; ++a) {
    std::vector<uint32_t>& begin = idx.begin[a];
    begin.assign(size_t(idx.n[a]) + 1, 0u);
    for (size_t i = 0; i < leaf_codes.size(); ++i) ++begin[cells[3 * i + a] - lo[a] + 1];
    for (size_t l = 1; l < begin.size(); ++l) begin[l] += begin[l - 1];
    std::vector<uint32_t> next(begin.begin(), begin.end() - 1);
    idx.order[a].assign(leaf_codes.size(), 0u);
    for (size_t i = 0; i < leaf_codes.size(); ++i)
      idx.order[a][next[cells[3 * i + a] - lo[a]]++] = uint32_t(i);
  }
  return idx;
}

LightSweepPlan plan_light_sweep(const Scene& scene, const OctreeHeader& header,
                                const LightSweepIndex& index, uint32_t seed) {
  LightSweepPlan plan;
  const uint32_t k_points = std::max<uint32_t>(1, scene.light_cache_samples);
  // Shared light points: z stratified over K strata, phi uniform (each uniform on the sphere's
  // area within its stratum), drawn on the host so both backends read the same points.
  plan.light_world.resize(k_points);
  for (uint32_t k = 0; k < k_points; ++k) {
    Rng rng = Rng::for_sample(seed ^ 0x2c1b3c6du, k, 0xa0000000u);
    const float z = 1.0f - 2.0f * ((float(k) + rng.uniform()) / float(k_points));
    const float rxy = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const float phi = 2.0f * kPi * rng.uniform();
    plan.light_world[k] = scene.light_position +
                          Vec3(rxy * std::cos(phi), rxy * std::sin(phi), z) * scene.light_radius;
  }
  if (index.n[0] == 0) {
    plan.why_not = "no leaves";
    return plan;
  }
  const double r = header.resolution;
  auto cell_coord = [&](const Vec3& y, int a) {
    const double w = a == 0 ? y.x : a == 1 ? y.y : y.z;
    const double m = a == 0 ? header.root_min.x : a == 1 ? header.root_min.y : header.root_min.z;
    return (w - m) / r - double(index.lo[a]);
  };
  float best = oc_inf();
  for (uint32_t a = 0; a < 3; ++a) {
    for (int32_t side : {1, -1}) {
      double slope = 0.0;
      bool beyond = true;
      for (const Vec3& y : plan.light_world) {
        const double ya = cell_coord(y, int(a));
        // Nearest layer centre to the light along a: beyond the box's face by more than half a
        // cell, so every segment leaves its own layer through the face toward the light.
        const double along = side > 0 ? ya - (double(index.n[a]) - 0.5) : 0.5 - ya;
        if (!(along > 0.5)) {
          beyond = false;
          break;
        }
        for (uint32_t b : {(a + 1) % 3, (a + 2) % 3}) {
          const double yb = cell_coord(y, int(b));
          const double lateral = std::max(std::fabs(yb - 0.5), std::fabs(yb - (index.n[b] - 0.5)));
          slope = std::max(slope, lateral / along);
        }
      }
      if (beyond && slope < best) {
        best = float(slope);
        plan.axis = a;
        plan.side = side;
      }
    }
  }
  if (!(best <= kMaxSweepSlope)) {
    std::ostringstream m;
    m << "the light is inside or beside the leaves' box (steepest slope "
      << (std::isfinite(best) ? best : 0.0f) << " > " << kMaxSweepSlope << " cells a layer)";
    plan.why_not = m.str();
    return plan;
  }
  plan.usable = true;
  plan.max_slope = best;
  const uint32_t a = plan.axis, u = (a + 1) % 3, v = (a + 2) % 3;
  plan.light_cell.resize(k_points);
  for (uint32_t k = 0; k < k_points; ++k) {
    const Vec3& y = plan.light_world[k];
    plan.light_cell[k] = Vec3(float(cell_coord(y, int(a))), float(cell_coord(y, int(u))),
                              float(cell_coord(y, int(v))));
  }
  return plan;
}

}  // namespace oc
