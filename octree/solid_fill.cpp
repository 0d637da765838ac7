// Solid fill: cells whose centres are inside the mesh, by parity of crossings along columns of
// cell centres in each of the three axis directions, combined by a majority vote. A column with
// an odd number of crossings (a hole in an open mesh) abstains instead of voting. The column
// machinery (octree/column_parity.h) is shared with the per-leaf coverage (octree/coverage.cpp).
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

#include "base/check.h"
#include "octree/build.h"
#include "octree/column_crossings.h"
#include "octree/column_parity.h"
#include "octree/morton.h"

namespace oc {

void centre_range(const Lattice& lat, const std::array<uint32_t, 3>& tri, int axis, int64_t& i0,
                  int64_t& i1) {
  centre_range_of(lat.p[tri[0]][axis], lat.p[tri[1]][axis], lat.p[tri[2]][axis], lat.lo[axis],
                  lat.hi[axis], i0, i1);
}

void triangle_crossings(const Lattice& lat, const std::array<uint32_t, 3>& tri, int w,
                        int64_t iu_lo, int64_t iu_hi, std::vector<Crossing>& out) {
  const uint32_t id[3] = {tri[0], tri[1], tri[2]};
  const Vec3d p[3] = {lat.p[id[0]], lat.p[id[1]], lat.p[id[2]]};
  triangle_column_crossings(p, id, w, lat.lo, lat.hi, iu_lo, iu_hi,
                            [&](int64_t iu, int64_t iv, double depth) {
                              out.push_back({lat.column(w, iu, iv), depth});
                            });
}

Lattice make_lattice(const NormalizedMesh& mesh, const LeafGrid& grid, uint32_t subdivisions) {
  const double inv = 1.0 / grid.resolution, k = double(subdivisions);
  Lattice lat;
  lat.p.resize(mesh.positions.size());
  Vec3d lo(INFINITY), hi(-INFINITY);
  for (size_t i = 0; i < lat.p.size(); ++i) {
    // Leaf-grid units first, then the exact power-of-two scaling to lattice units.
    lat.p[i] = (mesh.positions[i] - grid.root_min) * inv * k;
    lo = vmin(lo, lat.p[i]);
    hi = vmax(hi, lat.p[i]);
  }
  const int64_t cells = int64_t(grid.cells) * int64_t(subdivisions);
  for (int a = 0; a < 3; ++a) {
    lat.lo[a] = std::max<int64_t>(0, int64_t(std::floor(lo[a])));
    lat.hi[a] = std::min<int64_t>(cells - 1, int64_t(std::floor(hi[a])));
  }
  return lat;
}

std::vector<Crossing> sorted_column_crossings(const Lattice& lat,
                                              const std::vector<std::array<uint32_t, 3>>& tris,
                                              int w, const std::atomic<bool>* cancel) {
  tbb::enumerable_thread_specific<std::vector<Crossing>> per_thread;
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, tris.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        if (cancel && cancel->load()) throw Error("octree build cancelled");
        auto& out = per_thread.local();
        for (size_t t = r.begin(); t != r.end(); ++t)
          triangle_crossings(lat, tris[t], w, lat.lo[(w + 1) % 3], lat.hi[(w + 1) % 3], out);
      });
  size_t total = 0;
  for (auto& c : per_thread) total += c.size();
  std::vector<Crossing> all;
  all.reserve(total);
  for (auto& c : per_thread) {
    all.insert(all.end(), c.begin(), c.end());
    std::vector<Crossing>().swap(c);
  }
  tbb::parallel_sort(all.begin(), all.end());
  return all;
}

std::vector<uint64_t> interior_cells(const NormalizedMesh& mesh, const LeafGrid& grid,
                                     const std::atomic<bool>* cancel) {
  const Lattice lat = make_lattice(mesh, grid, 1);
  const int64_t* b0 = lat.lo;
  const int64_t* b1 = lat.hi;
  const uint64_t box_cells = uint64_t(lat.n(0)) * uint64_t(lat.n(1)) * uint64_t(lat.n(2));
  // Per cell: bits 0-1 inside votes, bits 2-3 valid votes; every axis starts out voting.
  std::vector<uint8_t> votes(box_cells, uint8_t(3 << 2));
  auto cell_index = [&](const int64_t c[3]) {
    return uint64_t((c[2] - b0[2]) * lat.n(1) + (c[1] - b0[1])) * uint64_t(lat.n(0)) +
           uint64_t(c[0] - b0[0]);
  };
  for (int w = 0; w < 3; ++w) {
    if (cancel && cancel->load()) throw Error("octree build cancelled");
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    const std::vector<Crossing> all = sorted_column_crossings(lat, *mesh.triangles, w, cancel);
    for_each_column(all, 0, all.size(), [&](size_t s, size_t e) {
      int64_t cell[3];
      lat.column_coords(w, all[s].column, cell[u], cell[v]);
      if ((e - s) % 2 == 1) {  // a hole: this axis abstains along the whole column
        for (cell[w] = b0[w]; cell[w] <= b1[w]; ++cell[w])
          votes[cell_index(cell)] -= uint8_t(1 << 2);
        return;
      }
      for (size_t c = s; c + 1 < e; c += 2) {
        int64_t k0, k1;
        samples_between(all[c].w, all[c + 1].w, k0, k1);
        for (cell[w] = std::max(k0, b0[w]); cell[w] <= std::min(k1, b1[w]); ++cell[w])
          votes[cell_index(cell)] += 1;
      }
    });
  }
  std::vector<uint64_t> out;
  int64_t c[3];
  for (c[2] = b0[2]; c[2] <= b1[2]; ++c[2])
    for (c[1] = b0[1]; c[1] <= b1[1]; ++c[1])
      for (c[0] = b0[0]; c[0] <= b1[0]; ++c[0]) {
        const uint8_t vt = votes[cell_index(c)];
        if (majority_inside(vt & 3, vt >> 2))
          out.push_back(morton_encode(uint32_t(c[0]), uint32_t(c[1]), uint32_t(c[2])));
      }
  return out;
}

}  // namespace oc
