// The column parity's decisions (octree/column_parity.h states the rule), for host and device:
// which samples lie strictly between two crossings, and the three axes' majority vote.
#pragma once

#include <cmath>
#include <cstdint>

#include "base/hostdev.h"

namespace oc {

// Samples k (centre k + 0.5, lattice units) strictly between crossings a <= b: [k0, k1], empty
// when k0 > k1.
OC_HD OC_INLINE void samples_between(double a, double b, int64_t& k0, int64_t& k1) {
  k0 = int64_t(floor(a - 0.5)) + 1;
  k1 = int64_t(ceil(b - 0.5)) - 1;
}

// The vote: inside votes of the axes that did not abstain, out of `valid` (0..3).
OC_HD constexpr bool majority_inside(int inside, int valid) {
  return valid > 0 && 2 * inside > valid;
}

}  // namespace oc
