// Volume model -> sparse octree with a density a leaf (octree/build_grid.h states the rules).
#include "octree/build_grid.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include "base/check.h"
#include "octree/morton.h"

namespace oc {

namespace {

constexpr double kNativeTolerance = 1e-6;  // relative: a resolution this close is the voxel size
constexpr double kMinOverlap = 1e-9;       // of a voxel's edge: less is rounding at a shared face

using detail::format_mib;
using detail::throw_if_cancelled;

// The world position of voxel index 0's minimum corner (W0 of the notes), per axis.
Vec3d grid_origin_world(const DensityGrid& g, const GridFrame& f) {
  return (g.corner - f.center) * f.scale;
}

// The placement of the root for leaf edge r: depth, minimum corner, and (native resolution
// only) the integer offset from voxel index to cell index.
struct RootPlacement {
  uint32_t depth = 0;
  Vec3d root_min{};
  int64_t offset[3] = {0, 0, 0};
};

RootPlacement place_root(const DensityGrid& g, const GridFrame& f, double r, bool native) {
  const Vec3d w0 = grid_origin_world(g, f);
  for (uint32_t d = 0; d <= uint32_t(kMaxOctreeDepth); ++d) {
    const double root_size = std::ldexp(r, int(d));
    const double half = 0.5 * root_size;
    RootPlacement p;
    p.depth = d;
    p.root_min = Vec3d(-half);
    const int64_t cells = int64_t(1) << d;
    bool fits = true;
    for (int k = 0; k < 3 && fits; ++k) {
      if (native) {
        // Cell coordinate of voxel 0's minimum face in the centred root; a whole number (within
        // rounding) needs no shift, else the root moves by the fraction so faces are cell planes.
        const double base = w0[k] / r + half / r;
        const double nearest = std::round(base);
        int64_t off;
        if (std::fabs(base - nearest) < 1e-9) {
          off = int64_t(nearest);
        } else {
          off = int64_t(std::floor(base));
          p.root_min[k] = -half + (base - double(off)) * r;
        }
        p.offset[k] = off;
        fits = int64_t(f.lo[k]) + off >= 0 && int64_t(f.hi[k]) + off < cells;
      } else {
        const double lo = w0[k] + double(f.lo[k]) * f.voxel_world;
        const double hi = w0[k] + double(int64_t(f.hi[k]) + 1) * f.voxel_world;
        fits = lo >= -half && hi <= half;
      }
    }
    if (fits) return p;
  }
  std::ostringstream s;
  s << "the grid does not fit an octree of " << kMaxOctreeDepth << " levels at resolution " << r
    << " (it lies too far from the origin for --keep-units, or the resolution is too fine)";
  throw Error(s.str());
}

// Interpolation::Linear: the voxels (cell codes, sorted, with their densities) become the cells
// between voxel centres. Cell d of the new root spans the centres of voxels d - 1 + e, e in
// {0, 1}^3, so the root moves by half a leaf (root_min - r / 2) and grows a level when a voxel
// sits in its last cell; a cell is a leaf when any of its 8 corner voxels is one (the trilinear
// field is zero elsewhere). Corner values come from the voxels by binary search, 0 where none.
void to_linear_cells(OctreeHeader& h, std::vector<uint64_t>& codes, std::vector<float>& density,
                     std::vector<float>& corners, const std::atomic<bool>* cancel) {
  uint32_t top = 0;
  for (uint64_t c : codes) {
    uint32_t x, y, z;
    morton_decode(c, x, y, z);
    top = std::max(top, std::max(x, std::max(y, z)));
  }
  uint32_t depth = h.depth;
  if (uint64_t(top) + 1 >= (uint64_t(1) << depth)) ++depth;
  if (depth > uint32_t(kMaxOctreeDepth)) {
    std::ostringstream s;
    s << "linear interpolation needs one more level than the " << kMaxOctreeDepth
      << " an octree has at resolution " << h.resolution << ": use a coarser --res";
    throw Error(s.str());
  }
  std::vector<uint64_t> cells;
  cells.reserve(codes.size() * 8);
  for (size_t i = 0; i < codes.size(); ++i) {
    if ((i & 0xffff) == 0) throw_if_cancelled(cancel);
    uint32_t x, y, z;
    morton_decode(codes[i], x, y, z);
    for (uint32_t e = 0; e < 8; ++e)
      cells.push_back(morton_encode(x + (e & 1u), y + ((e >> 1) & 1u), z + (e >> 2)));
  }
  tbb::parallel_sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  throw_if_cancelled(cancel);
  std::vector<float> mean(cells.size());
  corners.assign(cells.size() * 8, 0.0f);
  for (size_t i = 0; i < cells.size(); ++i) {
    if ((i & 0xffff) == 0) throw_if_cancelled(cancel);
    uint32_t x, y, z;
    morton_decode(cells[i], x, y, z);
    double sum = 0.0;
    for (uint32_t e = 0; e < 8; ++e) {
      const uint32_t cx = x + (e & 1u), cy = y + ((e >> 1) & 1u), cz = z + (e >> 2);
      if (cx == 0 || cy == 0 || cz == 0) continue;  // voxel -1: none
      const uint64_t code = morton_encode(cx - 1, cy - 1, cz - 1);
      const auto it = std::lower_bound(codes.begin(), codes.end(), code);
      if (it == codes.end() || *it != code) continue;
      const float v = density[size_t(it - codes.begin())];
      corners[i * 8 + e] = v;
      sum += double(v);
    }
    mean[i] = float(sum * 0.125);
  }
  for (int k = 0; k < 3; ++k) h.root_min[k] -= 0.5 * h.resolution;
  h.depth = depth;
  h.root_size = std::ldexp(h.resolution, int(depth));
  codes.swap(cells);
  density.swap(mean);
}

}  // namespace

GridFrame grid_frame(const Mesh& mesh, double cutoff, bool keep_units) {
  OC_CHECK(mesh.grid != nullptr);
  const DensityGrid& g = *mesh.grid;
  if (!std::isfinite(cutoff)) throw Error("--density-cutoff must be a finite number");
  GridFrame f;
  for (int k = 0; k < 3; ++k) {
    f.lo[k] = INT32_MAX;
    f.hi[k] = INT32_MIN;
  }
  for (size_t i = 0; i < g.voxels.size(); ++i) {
    if (!(double(g.values[i]) > cutoff)) continue;
    ++f.voxels;
    for (int k = 0; k < 3; ++k) {
      f.lo[k] = std::min(f.lo[k], g.voxels[i][k]);
      f.hi[k] = std::max(f.hi[k], g.voxels[i][k]);
    }
  }
  if (f.voxels == 0) {
    std::ostringstream s;
    s << mesh.source << ": no voxel of grid '" << g.name << "' has a density above the cutoff "
      << cutoff << " (" << g.voxels.size() << " active voxels)";
    throw Error(s.str());
  }
  const double v = g.voxel_size;
  Vec3d lo, hi;
  double extent = 0.0;
  for (int k = 0; k < 3; ++k) {
    lo[k] = g.corner[k] + double(f.lo[k]) * v;
    hi[k] = g.corner[k] + (double(f.hi[k]) + 1.0) * v;
    extent = std::max(extent, hi[k] - lo[k]);
  }
  if (keep_units || g.octocloud_frame) {
    f.center = Vec3d(0.0);
    f.scale = 1.0;
  } else {
    f.center = (lo + hi) * 0.5;
    f.scale = 1.0 / extent;
  }
  f.voxel_world = v * f.scale;
  if (!std::isfinite(f.voxel_world) || !(f.voxel_world > 0.0))
    throw Error(mesh.source + ": the grid's voxel size cannot be placed in world units");
  return f;
}

double grid_resolution(const GridFrame& f, const BuildOptions& opt) {
  if (opt.resolution_from_grid) return f.voxel_world;
  const double r = opt.resolution;
  if (!std::isfinite(r) || !(r > 0.0)) {
    std::ostringstream s;
    s << "resolution must be a positive finite number, got " << r;
    throw Error(s.str());
  }
  if (std::fabs(r - f.voxel_world) <= kNativeTolerance * f.voxel_world) return f.voxel_world;
  if (r < f.voxel_world) {
    std::ostringstream s;
    s.precision(9);
    s << "resolution " << r << " is finer than the grid's voxel size " << f.voxel_world
      << " (world units): use --res " << f.voxel_world << " (the grid's own) or coarser";
    throw Error(s.str());
  }
  return r;
}

OctreeEstimate estimate_grid_octree(const GridFrame& f, double r, Interpolation interpolation) {
  OctreeEstimate e;
  const double n = double(f.voxels);
  const bool native = std::fabs(r - f.voxel_world) <= kNativeTolerance * f.voxel_world;
  // The leaf cells the voxels' box can touch (one more a side than its width in leaves), and for
  // linear interpolation the cells between voxel centres: one more layer again.
  double box = 1.0, box1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double span = std::ceil((double(f.hi[k]) - double(f.lo[k]) + 1.0) * f.voxel_world / r);
    box *= span + 1.0;
    box1 *= span + 2.0;
  }
  const double voxel_leaves = native ? n : std::min(n * 8.0, box);
  // Linear: at most 8 cells a voxel.
  const bool linear = interpolation == Interpolation::Linear;
  const double leaves = linear ? std::min(voxel_leaves * 8.0, box1) : voxel_leaves;
  e.leaves = uint64_t(std::min(leaves, 1.8e19));
  // Leaf codes (8), densities (4), nodes (at most one a leaf, 8), the light cache (4); the sort's
  // copy of the codes at native resolution, the accumulation map's entries (about 64) when coarser;
  // linear: 8 corner values a leaf (32) and the 8 candidate cells a voxel (64) before the sort.
  double bytes = voxel_leaves * (8.0 + 4.0 + 8.0 + 4.0) + (native ? n * 12.0 : voxel_leaves * 64.0);
  if (linear) bytes += leaves * (8.0 + 4.0 + 8.0 + 4.0 + 32.0) + voxel_leaves * 64.0;
  e.bytes = uint64_t(std::min(bytes, 1.8e19));
  e.root_size = r;
  return e;
}

Octree build_octree_from_grid(const Mesh& mesh, const BuildOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  validate_mesh(mesh);
  if (!(opt.max_octree_mb > 0.0)) throw Error("the octree memory budget must be positive");
  const DensityGrid& g = *mesh.grid;
  const GridFrame f = grid_frame(mesh, opt.density_cutoff, opt.keep_units);
  const double r = grid_resolution(f, opt);
  const bool native = r == f.voxel_world;
  const double budget = opt.max_octree_mb * 1048576.0;
  const OctreeEstimate est = estimate_grid_octree(f, r, opt.interpolation);
  if (double(est.bytes) > budget) {
    std::ostringstream s;
    s.precision(6);
    s << mesh.source << ": resolution " << r << " needs an estimated "
      << format_mib(double(est.bytes)) << " (~" << est.leaves << " leaves from " << f.voxels
      << " voxels), over the octree memory "
      << "budget of " << format_mib(budget);
    if (!opt.budget_note.empty()) s << " (" << opt.budget_note << ")";
    for (int j = 1; j <= 80; ++j) {
      const double rj = r * std::pow(2.0, j / 8.0);
      if (double(estimate_grid_octree(f, rj, opt.interpolation).bytes) <= budget) {
        s << "; the finest resolution that fits is --res " << rj;
        break;
      }
    }
    throw Error(s.str());
  }
  const RootPlacement root = place_root(g, f, r, native);
  if (opt.on_estimate) {
    OctreeEstimate e = est;
    e.depth = root.depth;
    e.root_size = std::ldexp(r, int(root.depth));
    opt.on_estimate(e);
  }
  Octree tree;
  tree.fill = Fill::Solid;  // a volume's leaves are its voxels, interior included
  tree.file_center = f.center;
  tree.scale = f.scale;
  OctreeHeader& h = tree.header;
  h.depth = root.depth;
  h.resolution = r;
  h.root_size = std::ldexp(r, int(root.depth));
  h.root_min = root.root_min;
  const int64_t cells = int64_t(1) << root.depth;

  std::vector<uint64_t> codes;
  std::vector<float> density;
  if (native) {
    // One leaf a voxel: (code, value) pairs sorted by code.
    std::vector<std::pair<uint64_t, float>> pairs;
    pairs.reserve(f.voxels);
    for (size_t i = 0; i < g.voxels.size(); ++i) {
      if ((i & 0xffff) == 0) throw_if_cancelled(opt.cancel);
      if (!(double(g.values[i]) > opt.density_cutoff)) continue;
      uint32_t c[3];
      for (int k = 0; k < 3; ++k) c[k] = uint32_t(int64_t(g.voxels[i][k]) + root.offset[k]);
      pairs.emplace_back(morton_encode(c[0], c[1], c[2]), g.values[i]);
    }
    if (opt.progress) opt.progress(0.3f);
    tbb::parallel_sort(pairs.begin(), pairs.end());
    for (size_t i = 1; i < pairs.size(); ++i)
      if (pairs[i].first == pairs[i - 1].first)
        throw Error(mesh.source + ": the grid lists a voxel twice (corrupt file)");
    codes.resize(pairs.size());
    density.resize(pairs.size());
    for (size_t i = 0; i < pairs.size(); ++i) {
      codes[i] = pairs[i].first;
      density[i] = pairs[i].second;
    }
  } else {
    // The box filter: every voxel adds value x shared volume to each leaf cell it overlaps (at
    // most two a side, since a leaf is at least a voxel wide), in voxel-volume units.
    const Vec3d w0 = grid_origin_world(g, f);
    const double L = r / f.voxel_world;  // leaf edge in voxels
    double u0[3];                        // the root's minimum corner in voxel-face coordinates
    for (int k = 0; k < 3; ++k) u0[k] = (h.root_min[k] - w0[k]) / f.voxel_world;
    std::unordered_map<uint64_t, double> sums;
    sums.reserve(size_t(std::min<uint64_t>(est.leaves, f.voxels * 8)));
    for (size_t i = 0; i < g.voxels.size(); ++i) {
      if ((i & 0xffff) == 0) {
        throw_if_cancelled(opt.cancel);
        if (opt.progress) opt.progress(0.6f * float(i) / float(g.voxels.size()));
      }
      const double v = double(g.values[i]);
      if (!(v > opt.density_cutoff)) continue;
      int64_t k0[3], k1[3];
      double w[3][2];
      for (int a = 0; a < 3; ++a) {
        const double lo = double(g.voxels[i][a]), hi = lo + 1.0;
        k0[a] = int64_t(std::floor((lo - u0[a]) / L));
        k1[a] = std::min<int64_t>(int64_t(std::floor((hi - u0[a]) / L)), k0[a] + 1);
        for (int64_t k = k0[a]; k <= k1[a]; ++k) {
          const double c_lo = u0[a] + double(k) * L, c_hi = u0[a] + double(k + 1) * L;
          const double o = std::min(hi, c_hi) - std::max(lo, c_lo);
          w[a][k - k0[a]] = (o > kMinOverlap && k >= 0 && k < cells) ? o : 0.0;
        }
      }
      for (int64_t x = k0[0]; x <= k1[0]; ++x)
        for (int64_t y = k0[1]; y <= k1[1]; ++y)
          for (int64_t z = k0[2]; z <= k1[2]; ++z) {
            const double wv = w[0][x - k0[0]] * w[1][y - k0[1]] * w[2][z - k0[2]];
            if (!(wv > 0.0)) continue;
            sums[morton_encode(uint32_t(x), uint32_t(y), uint32_t(z))] += v * wv;
          }
    }
    throw_if_cancelled(opt.cancel);
    std::vector<std::pair<uint64_t, double>> sorted(sums.begin(), sums.end());
    std::unordered_map<uint64_t, double>().swap(sums);
    tbb::parallel_sort(sorted.begin(), sorted.end());
    const double inv_volume = 1.0 / (L * L * L);
    codes.resize(sorted.size());
    density.resize(sorted.size());
    for (size_t i = 0; i < sorted.size(); ++i) {
      codes[i] = sorted[i].first;
      density[i] = float(sorted[i].second * inv_volume);
    }
  }
  if (codes.empty()) throw Error(mesh.source + ": no leaf cells");
  if (codes.size() > 0xffffffffull) throw Error("too many leaves for 32-bit indices");
  std::vector<float> corners;
  if (opt.interpolation == Interpolation::Linear)
    to_linear_cells(h, codes, density, corners, opt.cancel);
  if (opt.progress) opt.progress(0.8f);
  build_levels(tree, std::move(codes));
  h.leaf_box = tree.leaf_cells_box();
  build_bricks(tree);
  tree.density = std::move(density);
  tree.density_corners = std::move(corners);
  if (opt.progress) opt.progress(1.0f);
  tree.build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return tree;
}

}  // namespace oc
