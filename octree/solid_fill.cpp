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
#include "octree/column_parity.h"
#include "octree/morton.h"

namespace oc {

namespace {

// Edge function of the canonical edge (lower vertex index first), so both triangles sharing an
// edge evaluate the same rounded number and the top-left rule counts a column on it once.
inline double edge_function(const double* pa, const double* pb, double pu, double pv) {
  return (pb[0] - pa[0]) * (pv - pa[1]) - (pb[1] - pa[1]) * (pu - pa[0]);
}

// A projected triangle, set up once for point tests with the top-left rule: p[i] are (u, v) of
// the vertices, id[i] their mesh indices.
struct Projected {
  const double* from[3];  // edge k's canonical end points (lower mesh index first)
  const double* to[3];
  bool forward[3];  // the triangle walks edge k (k -> k + 1) in canonical direction
  bool own[3];      // edge k owns the points on it (top-left rule, for this orientation)
  double area;      // signed, twice the projected area
};

// False for a zero-area projection (no column crosses it).
inline bool project(const double p[3][2], const uint32_t id[3], Projected& t) {
  // Orientation from the signed area.
  t.area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
  if (t.area == 0.0) return false;
  for (int k = 0; k < 3; ++k) {
    const int i = k, j = (k + 1) % 3;
    t.forward[k] = id[i] < id[j];
    t.from[k] = t.forward[k] ? p[i] : p[j];
    t.to[k] = t.forward[k] ? p[j] : p[i];
    // Direction of the edge as the triangle walks it (i -> j); for a clockwise triangle the walk
    // direction flips, and so does ownership.
    const double du = p[j][0] - p[i][0], dv = p[j][1] - p[i][1];
    const bool owns = dv > 0.0 || (dv == 0.0 && du < 0.0);
    t.own[k] = t.area > 0.0 ? owns : !owns;
  }
  return true;
}

// Point (pu, pv) inside the projected triangle, with its barycentric weights.
inline bool inside_2d(const Projected& t, double pu, double pv, double& b0, double& b1,
                      double& b2) {
  double e[3];
  const double s = t.area > 0.0 ? 1.0 : -1.0;
  for (int k = 0; k < 3; ++k) {
    const double f = edge_function(t.from[k], t.to[k], pu, pv);
    e[k] = t.forward[k] ? f : -f;
    const double ek = e[k] * s;
    if (ek < 0.0 || (ek == 0.0 && !t.own[k])) return false;
  }
  // Barycentric weights of the vertex opposite each edge.
  b0 = e[1] / t.area;
  b1 = e[2] / t.area;
  b2 = e[0] / t.area;
  return true;
}

}  // namespace

void centre_range(const Lattice& lat, const std::array<uint32_t, 3>& tri, int axis, int64_t& i0,
                  int64_t& i1) {
  const double a = lat.p[tri[0]][axis], b = lat.p[tri[1]][axis], c = lat.p[tri[2]][axis];
  i0 = std::max<int64_t>(lat.lo[axis], int64_t(std::ceil(std::min({a, b, c}) - 0.5)));
  i1 = std::min<int64_t>(lat.hi[axis], int64_t(std::floor(std::max({a, b, c}) - 0.5)));
}

void triangle_crossings(const Lattice& lat, const std::array<uint32_t, 3>& tri, int w,
                        int64_t iu_lo, int64_t iu_hi, std::vector<Crossing>& out) {
  const int u = (w + 1) % 3, v = (w + 2) % 3;
  const uint32_t id[3] = {tri[0], tri[1], tri[2]};
  double q[3][2];
  double qw[3];
  for (int k = 0; k < 3; ++k) {
    q[k][0] = lat.p[id[k]][u];
    q[k][1] = lat.p[id[k]][v];
    qw[k] = lat.p[id[k]][w];
  }
  // Column centres (i + 0.5) inside the projected bounding box.
  int64_t i0, i1, j0, j1;
  centre_range(lat, tri, u, i0, i1);
  centre_range(lat, tri, v, j0, j1);
  i0 = std::max(i0, iu_lo);
  i1 = std::min(i1, iu_hi);
  Projected t;
  if (i0 > i1 || j0 > j1 || !project(q, id, t)) return;
  for (int64_t i = i0; i <= i1; ++i)
    for (int64_t j = j0; j <= j1; ++j) {
      double l0, l1, l2;
      if (!inside_2d(t, i + 0.5, j + 0.5, l0, l1, l2)) continue;
      out.push_back({lat.column(w, i, j), l0 * qw[0] + l1 * qw[1] + l2 * qw[2]});
    }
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
