// The per-leaf coverage's vote state and value (BuildOptions::coverage, octree/build.h), for host
// and device: the CPU coverage (octree/coverage.cpp) and the pipeline (octree/build_pipeline.h)
// share them. A leaf's 64 sub-cells are the bits a_x + 4 a_y + 16 a_z of a 64-bit mask.
#pragma once

#include <cstdint>

#include "base/hostdev.h"
#include "octree/column_parity_vote.h"

namespace oc {

// Sub-cells per leaf edge for the coverage (k; k^3 = 64 samples a leaf).
constexpr uint32_t kCoverageSubdivisions = 4;

// A leaf's votes so far, one bit a sub-cell in each mask, as a state machine over the axes
// (x, then y, then z) that needs 2 bits a sub-cell instead of two 2-bit counters:
//  - after x: a = inside by x, b = x abstains;
//  - after y: the outcome the z vote can still change, coded c = a + 2 b: 0 outside whatever z
//    says, 1 inside only if z says inside, 2 inside unless z says outside, 3 inside whatever z
//    says;
//  - after z: a = inside by the majority (majority_inside), b = 0.
// No initial value: the x pass (apply_axis with w = 0) sets every leaf's, first touching the
// memory in parallel.
struct LeafVotes {
  uint64_t a, b;
};

// One axis's result for a leaf's sub-cells: `in` inside by axis w, `ab` abstaining (disjoint;
// the others are outside by w). Every leaf gets exactly one call per axis, in axis order.
OC_HD constexpr void apply_axis(LeafVotes& v, int w, uint64_t in, uint64_t ab) {
  if (w == 0) {
    v.a = in, v.b = ab;
  } else if (w == 1) {
    const uint64_t both_in = v.a & in, one_in = v.a ^ in;
    const uint64_t any_ab = v.b | ab, both_ab = v.b & ab;
    const uint64_t unless_out = one_in & any_ab;               // 1 of 1 valid inside
    const uint64_t only_if_in = (one_in & ~any_ab) | both_ab;  // 1 of 2, or none valid
    v.a = both_in | only_if_in;
    v.b = both_in | unless_out;
  } else {
    const uint64_t out = ~in & ~ab;
    v.a = (in & (v.a | v.b)) | (ab & v.b) | (out & v.a & v.b);
    v.b = 0;
  }
}

// The state machine equals majority_inside for every outcome of the three axes.
constexpr bool state_machine_matches() {
  for (int code = 0; code < 27; ++code) {
    LeafVotes v{0, 0};
    int inside = 0, valid = 0;
    for (int w = 0, c = code; w < 3; ++w, c /= 3) {
      const int outcome = c % 3;  // 0 outside, 1 inside, 2 abstains
      apply_axis(v, w, outcome == 1 ? 1 : 0, outcome == 2 ? 1 : 0);
      inside += outcome == 1;
      valid += outcome != 2;
    }
    if ((v.a & 1) != uint64_t(majority_inside(inside, valid))) return false;
  }
  return true;
}
static_assert(state_machine_matches(), "the vote state machine differs from majority_inside");

// q = round(255 * count / 64), halves up, in integers.
OC_HD OC_INLINE uint8_t coverage_value(uint64_t inside) {
#if OC_ON_DEVICE
  const uint32_t count = uint32_t(__popcll(inside));
#else
  const uint32_t count = uint32_t(__builtin_popcountll(inside));
#endif
  return uint8_t((255u * count + 32u) / 64u);
}

}  // namespace oc
