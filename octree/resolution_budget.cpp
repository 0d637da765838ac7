#include "octree/resolution_budget.h"

#include <cmath>

namespace oc {

namespace {

// The finest resolution searched: depth 16 (65536 leaves per axis). Much finer, estimate_octree's
// figures for solid fills pass 2^64 and wrap around in its double -> uint64_t conversion (they
// then look tiny); no budget of a few hundred GiB fits anything finer on a real mesh anyway.
constexpr int kFinestLog2 = -16;

bool fits(const NormalizedMesh& mesh, Fill fill, bool coverage, double budget_bytes, double r) {
  BuildOptions o;
  o.resolution = r;
  o.fill = fill;
  o.coverage = coverage;
  const OctreeEstimate e = estimate_octree(mesh, o);
  // A non-empty mesh always has leaves and bytes; zero means the estimate wrapped around.
  return e.bytes > 0 && e.leaves > 0 && double(e.bytes) <= budget_bytes;
}

}  // namespace

bool resolution_fits_budget(const NormalizedMesh& mesh, Fill fill, double resolution,
                            double max_octree_mb, bool coverage) {
  return fits(mesh, fill, coverage, max_octree_mb * 1048576.0, resolution);
}

double finest_resolution_within_budget(const NormalizedMesh& mesh, Fill fill, double max_octree_mb,
                                       bool coverage) {
  const double budget = max_octree_mb * 1048576.0;
  if (!fits(mesh, fill, coverage, budget, 1.0)) return 1.0;
  double coarse = 0.0, fine = double(kFinestLog2);  // log2 of the resolution
  if (fits(mesh, fill, coverage, budget, std::exp2(fine))) return std::exp2(fine);
  // Invariant: exp2(coarse) fits, exp2(fine) does not.
  while (coarse - fine > 1.0 / 64.0) {
    const double mid = 0.5 * (coarse + fine);
    if (fits(mesh, fill, coverage, budget, std::exp2(mid)))
      coarse = mid;
    else
      fine = mid;
  }
  const double r = std::exp2(coarse);
  // Round up to 3 significant digits; a coarser resolution never needs more memory.
  const double scale = std::pow(10.0, 2.0 - std::floor(std::log10(r)));
  const double rounded = std::ceil(r * scale) / scale;
  return fits(mesh, fill, coverage, budget, rounded) ? rounded : r;
}

}  // namespace oc
