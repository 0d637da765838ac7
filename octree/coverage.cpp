// Per-leaf coverage (BuildOptions::coverage, octree/build.h): the fraction of each leaf inside
// the mesh's solid, from k x k x k sub-cell samples decided by the solid fill's column parity
// (octree/column_parity.h) on the leaf grid subdivided k times.
//
// Memory stays proportional to the leaves and the surface, never to the sub-cell box: per leaf
// 16 bytes of votes (2 bits a sub-cell), a visited byte and 8 bytes of column order (reused by the
// three axes); per axis, the triangles of each row of leaf columns (4 bytes a triangle and row it
// reaches) and a column index over the leaves' 2-D box (4 bytes a leaf column); the crossings of
// the sub-cell columns with the triangles live one row of leaf columns at a time, per thread.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "base/check.h"
#include "octree/build.h"
#include "octree/column_parity.h"
#include "octree/coverage_votes.h"
#include "octree/morton.h"

namespace oc {

namespace {

constexpr int64_t K = int64_t(kCoverageSubdivisions);
static_assert(K * K * K == 64, "a leaf's sub-cells fill one 64-bit mask");

// Bit of sub-cell (a_x, a_y, a_z) in a leaf's masks (each 0 .. K-1).
constexpr int sub_bit(const int64_t a[3]) {
  return int(a[0] + K * a[1] + K * K * a[2]);
}

// Sub-cells (a_u, a_v, a_w) of a leaf for a_w in [a0, a1], along axis w.
uint64_t column_mask(int w, int64_t au, int64_t av, int64_t a0, int64_t a1) {
  int64_t a[3];
  a[(w + 1) % 3] = au;
  a[(w + 2) % 3] = av;
  uint64_t m = 0;
  for (a[w] = a0; a[w] <= a1; ++a[w]) m |= 1ull << sub_bit(a);
  return m;
}

// The leaves of each leaf column along axis w, each column's sorted by L_w: a counting sort over
// the leaves' bounding box in (u, v), stable in Morton order (which orders a column by L_w). One
// object serves the three axes, so its buffers are allocated (and first touched) once.
struct ColumnLeaves {
  int64_t lo_u = 0, lo_v = 0, n_u = 0, n_v = 0;  // the leaves' box in (u, v), leaf cells
  std::vector<uint32_t> start;                   // per column (u major), n_u * n_v + 1
  std::vector<uint32_t> lw, leaf;                // per entry: L_w and the leaf index

  // box_lo, box_hi: the leaves' cell box (inclusive), the same for every axis.
  void build(const std::vector<uint64_t>& codes, int w, const uint32_t box_lo[3],
             const uint32_t box_hi[3]) {
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    auto cell = [&](size_t i, uint32_t c[3]) { morton_decode(codes[i], c[0], c[1], c[2]); };
    uint32_t c[3];
    lo_u = box_lo[u], lo_v = box_lo[v];
    n_u = int64_t(box_hi[u]) - lo_u + 1, n_v = int64_t(box_hi[v]) - lo_v + 1;
    start.assign(size_t(n_u * n_v) + 1, 0);
    for (size_t i = 0; i < codes.size(); ++i) {
      cell(i, c);
      ++start[index(c[u], c[v]) + 1];
    }
    for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
    std::vector<uint32_t> next(start.begin(), start.end() - 1);
    lw.resize(codes.size());
    leaf.resize(codes.size());
    for (size_t i = 0; i < codes.size(); ++i) {
      cell(i, c);
      const uint32_t at = next[index(c[u], c[v])]++;
      lw[at] = c[w];
      leaf[at] = uint32_t(i);
    }
  }
  size_t index(int64_t cu, int64_t cv) const { return size_t((cu - lo_u) * n_v + (cv - lo_v)); }
  // Entries [first, last) of leaf column (cu, cv); empty outside the box.
  void range(int64_t cu, int64_t cv, size_t& first, size_t& last) const {
    first = last = 0;
    if (cu < lo_u || cu >= lo_u + n_u || cv < lo_v || cv >= lo_v + n_v) return;
    first = start[index(cu, cv)];
    last = start[index(cu, cv) + 1];
  }
};

// The triangles whose extent along u holds a sub-cell column centre of each row of leaf columns
// (leaf coordinate cu along u, rows row0 ..), as one list per row (compressed rows).
struct RowTriangles {
  int64_t row0 = 0;
  std::vector<size_t> start;  // per row, count() + 1
  std::vector<uint32_t> tri;

  RowTriangles(const Lattice& lat, const std::vector<std::array<uint32_t, 3>>& tris, int u) {
    row0 = lat.lo[u] / K;
    start.assign(size_t(lat.hi[u] / K - row0 + 2), 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<size_t> next(start.begin(), start.end() - 1);
      for (size_t t = 0; t < tris.size(); ++t) {
        int64_t i0, i1;
        centre_range(lat, tris[t], u, i0, i1);
        if (i0 > i1) continue;
        for (int64_t r = i0 / K; r <= i1 / K; ++r) {
          if (pass == 0)
            ++start[size_t(r - row0) + 1];
          else
            tri[next[size_t(r - row0)]++] = uint32_t(t);
        }
      }
      if (pass == 0) {
        for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
        tri.resize(start.back());
      }
    }
  }
  size_t count() const { return start.size() - 1; }
};

// One sub-cell column of a leaf column: sub-cell (a_u, a_v) and its crossings all[s, e).
struct FineColumn {
  int64_t au, av;
  size_t s, e;
};

// Per-thread scratch: one leaf column's inside masks as differences (XOR) between neighbours.
// Each sub-cell bit belongs to one sub-cell column, and one column's intervals are disjoint, so
// XOR-ing a mask in at the start and the end of its leaf range and taking the prefix XOR gives
// the union of the ranges' masks, at a cost per interval, not per leaf and interval.
struct ColumnMasks {
  std::vector<uint64_t> diff;
};

// The votes of one axis w.
struct AxisPass {
  const Lattice& lat;  // sub-cell lattice
  const std::vector<std::array<uint32_t, 3>>& tris;
  int w;
  const ColumnLeaves& leaves;
  LeafVotes* votes;
  std::vector<uint8_t>& visited;  // per leaf: apply_axis done for this axis

  int64_t iu_of(const Crossing& c) const {
    int64_t iu, iv;
    lat.column_coords(w, c.column, iu, iv);
    return iu;
  }
  int64_t iv_of(const Crossing& c) const {
    int64_t iu, iv;
    lat.column_coords(w, c.column, iu, iv);
    return iv;
  }

  // Sub-cells of the leaves lw[0, n) (their L_w, sorted) inside by one sub-cell column, as
  // differences in diff; the column's sub-cells abstaining in every leaf go to `abstain`.
  void mark(const std::vector<Crossing>& all, const FineColumn& f, const uint32_t* lw, size_t n,
            ColumnMasks& m, uint64_t& abstain) const {
    const uint64_t line = column_mask(w, f.au, f.av, 0, K - 1);
    if ((f.e - f.s) % 2 == 1) {  // a hole: this axis abstains for every sub-cell of the column
      abstain |= line;
      return;
    }
    auto toggle = [&](size_t j0, size_t j1, uint64_t mask) {  // leaves [j0, j1)
      m.diff[j0] ^= mask;
      m.diff[j1] ^= mask;
    };
    for (size_t c = f.s; c + 1 < f.e; c += 2) {
      int64_t k0, k1;  // sub-cell samples along w strictly between the pair
      samples_between(all[c].w, all[c + 1].w, k0, k1);
      k0 = std::max<int64_t>(k0, 0);
      if (k0 > k1) continue;
      size_t ja = size_t(std::lower_bound(lw, lw + n, uint32_t(k0 / K)) - lw);
      size_t jb = size_t(std::upper_bound(lw + ja, lw + n, uint32_t(k1 / K)) - lw);
      if (ja == jb) continue;  // no leaf holds these samples
      // The end leaves may hold part of the range; every leaf between holds all of it.
      auto part = [&](size_t j) {
        const int64_t sub0 = int64_t(lw[j]) * K;  // the leaf's first sample along w
        return column_mask(w, f.au, f.av, std::max<int64_t>(k0 - sub0, 0),
                           std::min(k1 - sub0, K - 1));
      };
      const uint64_t first = part(ja);
      if (first != line || jb - ja == 1) {
        toggle(ja, ja + 1, first);
        ++ja;
      }
      if (ja == jb) continue;
      const uint64_t last = part(jb - 1);
      if (last != line) {
        toggle(jb - 1, jb, last);
        --jb;
      }
      if (ja < jb) toggle(ja, jb, line);
    }
  }

  // Leaf column (cu, cv): its masks from its sub-cell columns, then one vote update a leaf.
  void vote_leaf_column(const std::vector<Crossing>& all, int64_t cu, int64_t cv,
                        const FineColumn* fine, int count, ColumnMasks& m) const {
    size_t first, last;
    leaves.range(cu, cv, first, last);
    if (first == last) return;  // no leaf in this leaf column
    const size_t n = last - first;
    m.diff.assign(n + 1, 0);
    uint64_t abstain = 0;
    for (int f = 0; f < count; ++f) mark(all, fine[f], leaves.lw.data() + first, n, m, abstain);
    uint64_t inside = 0;
    for (size_t j = 0; j < n; ++j) {
      inside ^= m.diff[j];
      const uint32_t leaf = leaves.leaf[first + j];
      apply_axis(votes[leaf], w, inside, abstain);
      visited[leaf] = 1;
    }
  }

  // One row of leaf columns (leaf coordinate cu along u): its crossings `all`, sorted, whose
  // sub-cell rows iu = K cu + a (at most K runs, each sorted by iv) are merged by leaf column.
  void vote_row(const std::vector<Crossing>& all, int64_t cu, ColumnMasks& m) const {
    struct Run {
      size_t i, end;
      int64_t au;
    } runs[K];
    int nr = 0;
    for (size_t i = 0; i < all.size(); ++nr) {
      const int64_t iu = iu_of(all[i]);
      size_t j = i;
      while (j < all.size() && iu_of(all[j]) == iu) ++j;
      runs[nr] = {i, j, iu % K};
      i = j;
    }
    for (;;) {
      int64_t cv = INT64_MAX;
      for (int r = 0; r < nr; ++r)
        if (runs[r].i < runs[r].end) cv = std::min(cv, iv_of(all[runs[r].i]) / K);
      if (cv == INT64_MAX) return;
      FineColumn fine[K * K];
      int count = 0;
      for (int r = 0; r < nr; ++r)
        for (Run& run = runs[r]; run.i < run.end && iv_of(all[run.i]) / K == cv;) {
          size_t t = run.i;
          while (t < run.end && all[t].column == all[run.i].column) ++t;
          fine[count++] = {run.au, iv_of(all[run.i]) % K, run.i, t};
          run.i = t;
        }
      vote_leaf_column(all, cu, cv, fine, count, m);
    }
  }

  // Rows of leaf columns, each with the triangles that reach its sub-cell columns, run in
  // parallel: they touch disjoint leaves, and a row's crossings live only while it runs.
  void run(const std::atomic<bool>* cancel) const {
    const int u = (w + 1) % 3;
    const RowTriangles rows(lat, tris, u);
    struct Scratch {
      std::vector<Crossing> crossings;
      ColumnMasks masks;
    };
    tbb::enumerable_thread_specific<Scratch> scratch;
    tbb::parallel_for(size_t(0), rows.count(), [&](size_t g) {
      if (cancel && cancel->load(std::memory_order_relaxed)) throw Error("octree build cancelled");
      const int64_t cu = rows.row0 + int64_t(g);
      Scratch& sc = scratch.local();
      sc.crossings.clear();
      for (size_t i = rows.start[g]; i < rows.start[g + 1]; ++i)
        triangle_crossings(lat, tris[rows.tri[i]], w, std::max(cu * K, lat.lo[u]),
                           std::min(cu * K + K - 1, lat.hi[u]), sc.crossings);
      std::sort(sc.crossings.begin(), sc.crossings.end());  // equal crossings are identical
      vote_row(sc.crossings, cu, sc.masks);
    });
  }
};

}  // namespace

std::vector<uint8_t> leaf_coverage(const NormalizedMesh& mesh, const LeafGrid& grid,
                                   const std::vector<uint64_t>& leaf_codes,
                                   const std::atomic<bool>* cancel,
                                   const std::function<void(float)>& progress) {
  OC_CHECK(leaf_codes.size() < 0xffffffffull);
  const Lattice lat = make_lattice(mesh, grid, kCoverageSubdivisions);
  // Leaf cell box: Morton order puts the extremes of each coordinate anywhere, so look at all.
  uint32_t box_lo[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX}, box_hi[3] = {0, 0, 0};
  for (uint64_t code : leaf_codes) {
    uint32_t c[3];
    morton_decode(code, c[0], c[1], c[2]);
    for (int k = 0; k < 3; ++k)
      box_lo[k] = std::min(box_lo[k], c[k]), box_hi[k] = std::max(box_hi[k], c[k]);
  }
  std::unique_ptr<LeafVotes[]> votes(new LeafVotes[leaf_codes.size()]);
  std::vector<uint8_t> visited(leaf_codes.size());
  ColumnLeaves leaves;
  for (int w = 0; w < 3; ++w) {
    leaves.build(leaf_codes, w, box_lo, box_hi);
    std::fill(visited.begin(), visited.end(), uint8_t(0));
    AxisPass{lat, *mesh.triangles, w, leaves, votes.get(), visited}.run(cancel);
    // Leaves in leaf columns without crossings: outside by this axis.
    tbb::parallel_for(size_t(0), leaf_codes.size(), [&](size_t i) {
      if (!visited[i]) apply_axis(votes[i], w, 0, 0);
    });
    if (progress) progress(float(w + 1) / 3.0f);
  }
  std::vector<uint8_t> out(leaf_codes.size());
  tbb::parallel_for(size_t(0), out.size(), [&](size_t i) { out[i] = coverage_value(votes[i].a); });
  return out;
}

}  // namespace oc
