// The finest octree resolution whose estimate (oc::estimate_octree) fits a memory budget: the
// lower end of the viewer's resolution slider, and named by build_octree's over-budget message.
// Host only (one estimate walks every triangle).
#pragma once

#include "octree/build.h"

namespace oc {

// `coverage`: the estimate with BuildOptions::coverage.
// Finest leaf edge r in [2^-16, 1] (world units) with estimate_octree(r).bytes <=
// max_octree_mb MiB, by bisection on log2(r) to 1/64 of an octave, then rounded up to three
// significant digits (so the slider's end shows a clean number that still fits). Returns 1 when
// even r = 1 does not fit (the build then reports the estimate).
double finest_resolution_within_budget(const NormalizedMesh& mesh, Fill fill, double max_octree_mb,
                                       bool coverage = false);

// Whether estimate_octree at `resolution` is within max_octree_mb MiB (and did not wrap around).
bool resolution_fits_budget(const NormalizedMesh& mesh, Fill fill, double resolution,
                            double max_octree_mb, bool coverage = false);

}  // namespace oc
