// The kernels of the data-parallel octree build (octree/build_pipeline.h): functors with an OC_HD
// operator()(index), run by the CPU's parallel-for (octree/build_pipeline_cpu.h) or by a CUDA
// launch (octree/cuda/octree_build_cuda.cu). Every pointer is memory of the executor's kind
// (host or device). Each kernel reproduces one step of the CPU builder (octree/build.cpp,
// solid_fill.cpp, coverage.cpp, bricks.cpp) with the same per-element code, so the result is the
// same to the byte.
#pragma once

#include <cstdint>
#include <cstring>

#include "base/hostdev.h"
#include "base/vec3.h"
#include "octree/column_crossings.h"
#include "octree/column_parity_vote.h"
#include "octree/coverage_votes.h"
#include "octree/morton.h"
#include "octree/octree.h"
#include "octree/voxelize_triangle.h"

namespace oc {

// A lattice column (iu, iv) as one sort key: iu in the high bits. Lattice coordinates are below
// 2^22 (2^20 leaf cells an axis, 4 sub-cells a leaf).
constexpr int kColumnCoordBits = 22;
constexpr int kColumnKeyBits = 2 * kColumnCoordBits;
OC_HD OC_INLINE uint64_t column_key(int64_t iu, int64_t iv) {
  return uint64_t(iu) << kColumnCoordBits | uint64_t(iv);
}
OC_HD OC_INLINE void column_coords(uint64_t key, int64_t& iu, int64_t& iv) {
  iu = int64_t(key >> kColumnCoordBits);
  iv = int64_t(key & ((1ull << kColumnCoordBits) - 1));
}

// A double as an unsigned key whose order is the double's (negative values below positive ones;
// -0 just below +0, which the parity treats alike).
OC_HD OC_INLINE uint64_t ordered_bits(double d) {
  uint64_t b;
  memcpy(&b, &d, sizeof b);
  return (b >> 63) ? ~b : (b | 0x8000000000000000ull);
}
OC_HD OC_INLINE double from_ordered_bits(uint64_t k) {
  const uint64_t b = (k >> 63) ? (k & 0x7fffffffffffffffull) : ~k;
  double d;
  memcpy(&d, &b, sizeof d);
  return d;
}

// Vertex i in cell units relative to the root's minimum corner: the CPU builder's
// ((file - file_center) * scale - root_min) * (1 / resolution), operation for operation.
struct LocalVerticesKernel {
  const Vec3* positions;  // file units
  Vec3d center;
  double scale;
  Vec3d root_min;
  double inv_res;
  Vec3d* local;
  OC_HD void operator()(uint32_t i) const {
    const Vec3d world = (Vec3d(positions[i]) - center) * scale;
    local[i] = (world - root_min) * inv_res;
  }
};

// Shell, pass 1: the number of cells each triangle overlaps.
struct ShellCountKernel {
  const Vec3d* local;
  const uint32_t* tris;  // 3 vertex indices a triangle
  uint32_t cells;
  uint32_t* counts;
  OC_HD void operator()(uint32_t t) const {
    uint32_t n = 0;
    voxelize_triangle(local[tris[3 * t]], local[tris[3 * t + 1]], local[tris[3 * t + 2]], cells,
                      [&](uint64_t) { ++n; });
    counts[t] = n;
  }
};

// Shell, pass 2: the cells' Morton codes at each triangle's offset.
struct ShellEmitKernel {
  const Vec3d* local;
  const uint32_t* tris;
  uint32_t cells;
  const uint64_t* offsets;
  uint64_t* codes;
  OC_HD void operator()(uint32_t t) const {
    uint64_t at = offsets[t];
    voxelize_triangle(local[tris[3 * t]], local[tris[3 * t + 1]], local[tris[3 * t + 2]], cells,
                      [&](uint64_t code) { codes[at++] = code; });
  }
};

// The crossings of triangle t with the columns along axis w of the lattice subdivided k times
// (vertices local * k, exact), inside the lattice box [box_lo, box_hi] (octree/column_parity.h).
struct CrossingSetup {
  const Vec3d* local;
  const uint32_t* tris;
  double k;
  int w;
  int64_t box_lo[3], box_hi[3];
  template <class Emit>
  OC_HD void run(uint32_t t, Emit&& emit) const {
    const uint32_t id[3] = {tris[3 * t], tris[3 * t + 1], tris[3 * t + 2]};
    const Vec3d p[3] = {local[id[0]] * k, local[id[1]] * k, local[id[2]] * k};
    const int u = (w + 1) % 3;
    triangle_column_crossings(p, id, w, box_lo, box_hi, box_lo[u], box_hi[u], emit);
  }
};

struct CrossingCountKernel {
  CrossingSetup setup;
  uint32_t* counts;
  OC_HD void operator()(uint32_t t) const {
    uint32_t n = 0;
    setup.run(t, [&](int64_t, int64_t, double) { ++n; });
    counts[t] = n;
  }
};

// Column keys and depths (ordered_bits) of triangle t's crossings at its offset.
struct CrossingEmitKernel {
  CrossingSetup setup;
  const uint64_t* offsets;
  uint64_t* columns;
  uint64_t* depths;
  OC_HD void operator()(uint32_t t) const {
    uint64_t at = offsets[t];
    setup.run(t, [&](int64_t iu, int64_t iv, double depth) {
      columns[at] = column_key(iu, iv);
      depths[at] = ordered_bits(depth);
      ++at;
    });
  }
};

// Runs of equal keys >> shift in a sorted array: flag[i] = 1 where a run starts.
struct RunStartKernel {
  const uint64_t* keys;
  uint32_t shift;
  uint32_t* flags;
  OC_HD void operator()(uint32_t i) const {
    flags[i] = (i == 0 || (keys[i] >> shift) != (keys[i - 1] >> shift)) ? 1u : 0u;
  }
};

// Each run's key (keys >> shift) and first index; starts[runs] = n.
struct RunScatterKernel {
  const uint64_t* keys;
  uint32_t shift;
  uint32_t n;
  const uint32_t* flags;
  const uint32_t* index;  // exclusive scan of flags
  uint64_t* run_keys;     // null when not wanted
  uint32_t* starts;       // runs + 1
  OC_HD void operator()(uint32_t i) const {
    if (flags[i]) {
      if (run_keys) run_keys[index[i]] = keys[i] >> shift;
      starts[index[i]] = i;
    }
    if (i + 1 == n) starts[index[i] + flags[i]] = n;
  }
};

// The solid fill's vote grid over the lattice box (x fastest, then y, then z): bits 0-1 inside
// votes, bits 2-3 valid votes (octree/solid_fill.cpp).
struct VoteGrid {
  int64_t lo[3], n[3];
  uint8_t* votes;
  OC_HD uint64_t index(const int64_t c[3]) const {
    return uint64_t((c[2] - lo[2]) * n[1] + (c[1] - lo[1])) * uint64_t(n[0]) +
           uint64_t(c[0] - lo[0]);
  }
};

struct VoteInitKernel {
  uint8_t* votes;
  OC_HD void operator()(uint32_t i) const { votes[i] = uint8_t(3 << 2); }
};

// One column along axis w (column_keys[c], its sorted crossings depths[starts[c] ..
// starts[c + 1]]): abstains along the whole column for an odd count, else adds an inside vote
// to the cells strictly between crossings 2m and 2m + 1. Columns touch disjoint cells.
struct SolidColumnVoteKernel {
  VoteGrid grid;
  int w;
  const uint64_t* column_keys;
  const uint32_t* starts;
  const uint64_t* depths;
  OC_HD void operator()(uint32_t c) const {
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    int64_t cell[3];
    column_coords(column_keys[c], cell[u], cell[v]);
    const uint32_t s = starts[c], e = starts[c + 1];
    const int64_t b0 = grid.lo[w], b1 = grid.lo[w] + grid.n[w] - 1;
    if ((e - s) % 2 == 1) {
      for (cell[w] = b0; cell[w] <= b1; ++cell[w]) grid.votes[grid.index(cell)] -= uint8_t(1 << 2);
      return;
    }
    for (uint32_t i = s; i + 1 < e; i += 2) {
      int64_t k0, k1;
      samples_between(from_ordered_bits(depths[i]), from_ordered_bits(depths[i + 1]), k0, k1);
      const int64_t a = k0 > b0 ? k0 : b0, b = k1 < b1 ? k1 : b1;
      for (cell[w] = a; cell[w] <= b; ++cell[w]) grid.votes[grid.index(cell)] += 1;
    }
  }
};

// Cell i of the vote grid is interior: its votes become the flag (1 or 0) for the compaction.
struct InteriorFlagKernel {
  uint8_t* votes;
  OC_HD void operator()(uint32_t i) const {
    const uint8_t vt = votes[i];
    votes[i] = majority_inside(vt & 3, vt >> 2) ? 1u : 0u;
  }
};

// The interior cells' Morton codes at out[index[i]] (grid.votes holds the flags).
struct InteriorEmitKernel {
  VoteGrid grid;
  const uint8_t* flags;
  const uint32_t* index;
  uint64_t* out;
  OC_HD void operator()(uint32_t i) const {
    if (!flags[i]) return;
    const uint64_t nx = uint64_t(grid.n[0]), ny = uint64_t(grid.n[1]);
    const uint64_t x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
    out[index[i]] =
        morton_encode(uint32_t(grid.lo[0] + int64_t(x)), uint32_t(grid.lo[1] + int64_t(y)),
                      uint32_t(grid.lo[2] + int64_t(z)));
  }
};

// The nodes of one level: node k lists its children below[first[k] .. first[k + 1]] (codes of
// the level below, grouped by parent), first child at child_base + first[k] (octree/octree.h).
struct NodeLevelKernel {
  const uint64_t* below;
  const uint32_t* first;
  uint32_t child_base;
  OctreeNode* nodes;  // this level's first node
  OC_HD void operator()(uint32_t k) const {
    OctreeNode node{child_base + first[k], 0, {0, 0, 0}};
    for (uint32_t j = first[k]; j < first[k + 1]; ++j)
      node.child_mask = uint8_t(node.child_mask | (1u << (below[j] & 7)));
    nodes[k] = node;
  }
};

// Brick k: the leaves leaf_codes[first[k] .. first[k + 1]] (one brick of 4 x 4 x 4 leaves).
struct BrickKernel {
  const uint64_t* leaf_codes;
  const uint32_t* first;
  OctreeBrick* bricks;
  OC_HD void operator()(uint32_t k) const {
    OctreeBrick b{0, first[k], 0};
    for (uint32_t j = first[k]; j < first[k + 1]; ++j) b.mask |= 1ull << (leaf_codes[j] & 63);
    bricks[k] = b;
  }
};

// Coverage, axis w: each leaf's 16 sub-cell columns along w looked up among the crossed columns
// (sorted keys, their crossings depths[starts[c] .. starts[c + 1]]); a column with an odd count
// abstains for its 4 sub-cells of the leaf, else its sub-cells strictly between crossings 2m and
// 2m + 1 are inside; columns without crossings are outside. Then the leaf's vote state takes
// the axis (apply_axis, octree/coverage_votes.h).
struct CoverageAxisKernel {
  const uint64_t* leaf_codes;
  int w;
  const uint64_t* column_keys;  // sorted, unique
  uint32_t columns;
  const uint32_t* starts;
  const uint64_t* depths;
  LeafVotes* votes;
  OC_HD uint32_t find(uint64_t key) const {  // index of key, or `columns` when absent
    uint32_t lo = 0, hi = columns;
    while (lo < hi) {
      const uint32_t mid = lo + (hi - lo) / 2;
      if (column_keys[mid] < key)
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo < columns && column_keys[lo] == key ? lo : columns;
  }
  OC_HD void operator()(uint32_t leaf) const {
    constexpr int64_t K = int64_t(kCoverageSubdivisions);
    const int u = (w + 1) % 3, v = (w + 2) % 3;
    uint32_t c[3];
    morton_decode(leaf_codes[leaf], c[0], c[1], c[2]);
    const int64_t first_w = int64_t(c[w]) * K;  // the leaf's first sample along w
    uint64_t in = 0, ab = 0;
    int64_t a[3];
    for (a[u] = 0; a[u] < K; ++a[u])
      for (a[v] = 0; a[v] < K; ++a[v]) {
        const uint32_t col = find(column_key(int64_t(c[u]) * K + a[u], int64_t(c[v]) * K + a[v]));
        if (col == columns) continue;
        uint64_t line = 0;
        for (a[w] = 0; a[w] < K; ++a[w]) line |= 1ull << (a[0] + K * a[1] + K * K * a[2]);
        const uint32_t s = starts[col], e = starts[col + 1];
        if ((e - s) % 2 == 1) {
          ab |= line;
          continue;
        }
        for (uint32_t i = s; i + 1 < e; i += 2) {
          int64_t k0, k1;
          samples_between(from_ordered_bits(depths[i]), from_ordered_bits(depths[i + 1]), k0, k1);
          const int64_t lo = k0 - first_w > 0 ? k0 - first_w : 0;
          const int64_t hi = k1 - first_w < K - 1 ? k1 - first_w : K - 1;
          for (a[w] = lo; a[w] <= hi; ++a[w]) in |= 1ull << (a[0] + K * a[1] + K * K * a[2]);
        }
      }
    apply_axis(votes[leaf], w, in, ab);
  }
};

struct CoverageValueKernel {
  const LeafVotes* votes;
  uint8_t* coverage;
  OC_HD void operator()(uint32_t leaf) const { coverage[leaf] = coverage_value(votes[leaf].a); }
};

}  // namespace oc
