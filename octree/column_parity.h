// Inside tests by ray parity along columns of a lattice (octree-internal, host only): the
// machinery shared by the solid fill (octree/solid_fill.cpp, one sample per leaf cell) and the
// per-leaf coverage (octree/coverage.cpp, k x k x k samples per leaf cell).
//
// Lattice frame: positions are in lattice units relative to the root's minimum corner, lattice
// cell i spans [i, i + 1] and its sample (centre) is at i + 0.5. The solid fill's lattice is the
// leaf grid (lattice unit = resolution); the coverage's lattice is the leaf grid subdivided k
// times (lattice unit = resolution / k, an exact power-of-two scaling of the leaf-grid frame).
//
// Along axis w (u = w + 1, v = w + 2, mod 3) the column (iu, iv) is the line through the sample
// centres (iu + 0.5, iv + 0.5, *). Its crossings are the depths along w where it meets a
// triangle, decided with a top-left rule on the triangle's projection, so a column through a
// shared edge or vertex of a closed mesh counts it once. With the crossings sorted, a sample is
// inside by that axis when its centre lies strictly between crossings 2m and 2m + 1; a column
// with an odd number of crossings (a hole in an open mesh) abstains for all its samples. The
// three axes vote: a sample is inside when more than half of the axes that did not abstain say
// so (and at least one did not).
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "base/vec3.h"
#include "octree/build.h"
#include "octree/column_parity_vote.h"

namespace oc {

struct Crossing {
  uint64_t column;  // LatticeBox::column(iu, iv)
  double w;         // crossing depth along the column axis, lattice units
  bool operator<(const Crossing& o) const {
    return column != o.column ? column < o.column : w < o.w;
  }
};

// The mesh's vertices in lattice units and the lattice cells [lo, hi] (inclusive, per axis,
// clamped to [0, cells)) that its bounding box touches.
struct Lattice {
  std::vector<Vec3d> p;  // vertex positions, lattice units
  int64_t lo[3], hi[3];
  int64_t n(int k) const { return hi[k] - lo[k] + 1; }
  // Column key along axis w, ordered by iu then iv (both inside [lo, hi]).
  uint64_t column(int w, int64_t iu, int64_t iv) const {
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    return uint64_t(iu - lo[u]) * uint64_t(n(v)) + uint64_t(iv - lo[v]);
  }
  void column_coords(int w, uint64_t column, int64_t& iu, int64_t& iv) const {
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    iu = lo[u] + int64_t(column / uint64_t(n(v)));
    iv = lo[v] + int64_t(column % uint64_t(n(v)));
  }
};

// `subdivisions` lattice cells per leaf edge (a power of two, so the scaling is exact).
Lattice make_lattice(const NormalizedMesh& mesh, const LeafGrid& grid, uint32_t subdivisions);

// Lattice cells [i0, i1] along `axis` whose centres (i + 0.5) lie within the triangle's extent,
// clamped to the lattice's box (empty when i0 > i1).
void centre_range(const Lattice& lattice, const std::array<uint32_t, 3>& tri, int axis, int64_t& i0,
                  int64_t& i1);

// Appends to out the crossings of triangle tri with the columns along axis w whose iu lies in
// [iu_lo, iu_hi] (and inside the lattice's box), in no particular order.
void triangle_crossings(const Lattice& lattice, const std::array<uint32_t, 3>& tri, int w,
                        int64_t iu_lo, int64_t iu_hi, std::vector<Crossing>& out);

// Every crossing of the lattice's columns along axis w, sorted by (column, depth): the same
// sequence for any thread count. Throws oc::Error when cancelled.
std::vector<Crossing> sorted_column_crossings(const Lattice& lattice,
                                              const std::vector<std::array<uint32_t, 3>>& tris,
                                              int w, const std::atomic<bool>* cancel);

// Calls f(begin, end) for each run [begin, end) of crossings of one column in all[s, e).
template <class F>
void for_each_column(const std::vector<Crossing>& all, size_t s, size_t e, F&& f) {
  while (s < e) {
    size_t t = s;
    while (t < e && all[t].column == all[s].column) ++t;
    f(s, t);
    s = t;
  }
}

}  // namespace oc
