// Mesh -> sparse octree: exact shell voxelisation, optional solid fill, bottom-up node layout.
#include "octree/build.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "base/check.h"
#include "base/enum_names.h"
#include "octree/build_grid.h"
#include "octree/morton.h"
#include "octree/resolution_budget.h"
#include "octree/voxelize_triangle.h"

namespace oc {

namespace detail {

std::string format_mib(double bytes) {
  std::ostringstream s;
  s.precision(bytes < 10 * 1048576.0 ? 2 : 0);
  s << std::fixed << bytes / 1048576.0 << " MiB";
  return s.str();
}

void throw_if_cancelled(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw Error("octree build cancelled");
}

}  // namespace detail

namespace {

using detail::format_mib;
using detail::throw_if_cancelled;

// Peak scratch of leaf_coverage (octree/coverage.cpp) in bytes, for `leaves` leaves at leaf edge r
// (world units): per leaf 16 bytes of votes, 1 visited and 8 of column order; a column index over
// the model's box (4 bytes a leaf column, the largest face of the box); the triangles of each row
// of leaf columns (4 bytes a row a triangle reaches); the crossings of the rows in flight
// (16 bytes each, one per sub-cell column centre inside a projected triangle, about its projected
// area in sub-cells; allow 16 rows in flight, twice while a row's vector grows).
double coverage_scratch_bytes(const NormalizedMesh& mesh, double r, double leaves) {
  Vec3d projected(0.0);  // twice the projected area on the plane normal to each axis, world units
  Vec3d lo(INFINITY), hi(-INFINITY);
  double row_spans = 0.0;
  for (const auto& t : *mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const Vec3d n = cross(b - a, c - a);
    projected = projected + Vec3d(std::fabs(n.x), std::fabs(n.y), std::fabs(n.z));
    row_spans += max_component(vmax(a, vmax(b, c)) - vmin(a, vmin(b, c))) / r + 2.0;
    lo = vmin(lo, vmin(a, vmin(b, c)));
    hi = vmax(hi, vmax(a, vmax(b, c)));
  }
  const Vec3d box_cells = (hi - lo) * (1.0 / r) + Vec3d(2.0);
  const double face = max_component(
      Vec3d(box_cells.x * box_cells.y, box_cells.y * box_cells.z, box_cells.z * box_cells.x));
  const double per_area = std::pow(double(kCoverageSubdivisions) / r, 2.0);  // sub-cells a unit
  const double crossings = 0.5 * max_component(projected) * per_area;
  const double rows = max_component(box_cells);
  return leaves * (16.0 + 1.0 + 8.0) + face * 4.0 + row_spans * 4.0 +
         crossings * 16.0 * 2.0 * std::min(1.0, 16.0 / rows);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The bricks, then (when asked for) the coverage of the finished leaves, progress in [0.5, 1].
void finish_octree(Octree& tree, const NormalizedMesh& nm, const BuildOptions& opt,
                   std::chrono::steady_clock::time_point t_start) {
  build_bricks(tree);
  if (opt.progress) opt.progress(opt.coverage ? 0.5f : 1.0f);
  if (opt.coverage) {
    std::function<void(float)> progress;
    if (opt.progress) progress = [&](float f) { opt.progress(0.5f + 0.5f * f); };
    tree.coverage =
        leaf_coverage(nm, leaf_grid(tree.header), tree.leaf_codes, opt.cancel, progress);
  }
  tree.build_seconds = seconds_since(t_start);
}

}  // namespace

const char* fill_name(Fill f) {
  return enum_name(kFillNames, f);
}
Fill parse_fill(const std::string& s) {
  return parse_enum(kFillNames, s, "fill");
}

void Octree::leaf_box(uint32_t leaf, Vec3d& lo, Vec3d& hi) const {
  uint32_t x, y, z;
  morton_decode(leaf_codes[leaf], x, y, z);
  const double r = header.resolution;
  lo = Vec3d(header.root_min.x + x * r, header.root_min.y + y * r, header.root_min.z + z * r);
  hi = Vec3d(lo.x + r, lo.y + r, lo.z + r);
}

CellBox Octree::leaf_cells_box() const {
  CellBox b;
  if (leaf_codes.empty()) return b;
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = UINT32_MAX;
    b.hi[k] = 0;
  }
  for (uint64_t code : leaf_codes) {
    uint32_t c[3];
    morton_decode(code, c[0], c[1], c[2]);
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], c[k]);
      b.hi[k] = std::max(b.hi[k], c[k] + 1);
    }
  }
  return b;
}

LeafGrid leaf_grid(const OctreeHeader& h) {
  return LeafGrid{h.root_min, h.resolution, 1u << h.depth};
}

MeshFrame mesh_frame(const Mesh& mesh) {
  OC_CHECK(!mesh.positions.empty());
  Vec3d lo(INFINITY), hi(-INFINITY);
  for (const Vec3& p : mesh.positions) {
    lo = vmin(lo, Vec3d(p));
    hi = vmax(hi, Vec3d(p));
  }
  const Vec3d ext = hi - lo;
  const double extent = max_component(ext);
  if (!(extent > 0.0) || !std::isfinite(extent))
    throw Error(mesh.source + ": the model has zero or non-finite extent");
  MeshFrame f;
  f.lo = lo;
  f.hi = hi;
  f.center = (lo + hi) * 0.5;
  f.scale = 1.0 / extent;
  return f;
}

void mesh_box_in_cells(const MeshFrame& f, const OctreeHeader& h, double k, Vec3d& lo, Vec3d& hi) {
  const double inv = 1.0 / h.resolution;
  lo = (((f.lo - f.center) * f.scale) - h.root_min) * inv * k;
  hi = (((f.hi - f.center) * f.scale) - h.root_min) * inv * k;
}

CellBox leaf_clip_box(const MeshFrame& f, const OctreeHeader& h) {
  Vec3d l, u;
  mesh_box_in_cells(f, h, 1.0, l, u);
  const double cells = double(1u << h.depth);
  CellBox b;
  for (int a = 0; a < 3; ++a) {
    // The voxeliser's own rule (octree/voxelize_triangle.h, cell_range): the closed cells that
    // touch [l, u] are ceil(l) - 1 .. floor(u).
    const double lo = std::ceil(l[a]) - 1.0, hi = std::floor(u[a]) + 1.0;  // [lo, hi) cells
    b.lo[a] = uint32_t(std::min(std::max(lo, 0.0), cells));
    b.hi[a] = uint32_t(std::min(std::max(hi, 0.0), cells));
  }
  return b;
}

NormalizedMesh normalize_mesh(const Mesh& mesh) {
  NormalizedMesh out;
  out.frame = mesh_frame(mesh);
  out.triangles = &mesh.triangles;
  out.positions.resize(mesh.positions.size());
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    out.positions[i] = (Vec3d(mesh.positions[i]) - out.frame.center) * out.frame.scale;
  return out;
}

uint32_t depth_for_resolution(double r) {
  if (!std::isfinite(r) || !(r > 0.0)) {
    std::ostringstream s;
    s << "resolution must be a positive finite number, got " << r;
    throw Error(s.str());
  }
  uint32_t depth = 0;
  double size = r;
  while (size < 1.0) {
    size *= 2.0;
    if (++depth > uint32_t(kMaxOctreeDepth)) {
      std::ostringstream s;
      s << "resolution " << r << " is too fine: the octree would need more than " << kMaxOctreeDepth
        << " levels (finest " << std::ldexp(1.0, -kMaxOctreeDepth) << ")";
      throw Error(s.str());
    }
  }
  return depth;
}

OctreeEstimate estimate_octree(const NormalizedMesh& mesh, const BuildOptions& opt) {
  OctreeEstimate e;
  e.depth = depth_for_resolution(opt.resolution);
  e.root_size = std::ldexp(opt.resolution, int(e.depth));
  const double r = opt.resolution, inv = 1.0 / r;
  const uint32_t cells = 1u << e.depth;
  // Per triangle: the cells near it (area and perimeter terms), never more than its box holds.
  double emitted = 0.0;
  for (const auto& t : *mesh.triangles) {
    const Vec3d a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const double area = 0.5 * length(cross(b - a, c - a));
    const double perim = length(b - a) + length(c - b) + length(a - c);
    const Vec3d lo = vmin(a, vmin(b, c)), hi = vmax(a, vmax(b, c));
    double box = 1.0;
    for (int k = 0; k < 3; ++k)
      box *= std::min(double(cells), std::floor((hi[k] - lo[k]) * inv) + 2.0);
    emitted += std::min(box, 3.0 * area * inv * inv + 2.0 * perim * inv + 8.0);
  }
  // Shared cells: a cell is hit by about 1 + (triangles per cell) emissions; bound the unique
  // leaves by the emissions and by the grid.
  const double grid = std::pow(double(cells), 3.0);
  double leaves = std::min(emitted, grid);
  double scratch = emitted * 8.0 * 2.0;  // per-thread codes and their merged, sorted copy
  if (opt.fill == Fill::Solid) {
    // Interior cells: bounded by the model's bounding box in cells (largest side is 1).
    Vec3d lo(INFINITY), hi(-INFINITY);
    for (const Vec3d& p : mesh.positions) {
      lo = vmin(lo, p);
      hi = vmax(hi, p);
    }
    double box = 1.0;
    for (int k = 0; k < 3; ++k)
      box *= std::min(double(cells), std::floor((hi[k] - lo[k]) * inv) + 2.0);
    leaves = std::min(leaves + box, grid);
    scratch += box * (1.0 + 8.0);  // vote grid (1 byte a cell) and interior codes
  }
  if (opt.coverage) scratch += coverage_scratch_bytes(mesh, r, leaves);
  // Finished octree: nodes (at most one per leaf), leaf codes, and a float per leaf of light cache;
  // with coverage, a byte per leaf more. Saturate: a double beyond 2^64 does not convert to
  // uint64_t.
  auto saturate = [](double v) { return v >= 1.8e19 ? UINT64_MAX : uint64_t(v); };
  e.leaves = saturate(leaves);
  e.bytes = saturate(scratch + leaves * (8.0 + 8.0 + 4.0 + (opt.coverage ? 1.0 : 0.0)));
  return e;
}

OctreeHeader octree_header_for(const BuildOptions& opt) {
  OctreeHeader h;
  h.depth = depth_for_resolution(opt.resolution);
  h.resolution = opt.resolution;
  h.root_size = std::ldexp(opt.resolution, int(h.depth));
  h.root_min = Vec3d(-0.5 * h.root_size);
  return h;
}

void check_octree_budget(const NormalizedMesh& nm, const BuildOptions& opt) {
  const uint32_t depth = depth_for_resolution(opt.resolution);
  if (!(opt.max_octree_mb > 0.0)) throw Error("the octree memory budget must be positive");
  const OctreeEstimate est = estimate_octree(nm, opt);
  const double budget = opt.max_octree_mb * 1048576.0;
  if (double(est.bytes) > budget) {
    std::ostringstream s;
    s << "resolution " << opt.resolution << " (" << fill_name(opt.fill) << ") needs an estimated "
      << format_mib(double(est.bytes)) << " (~" << est.leaves << " leaves, depth " << depth
      << "), over the octree memory budget of " << format_mib(budget);
    if (!opt.budget_note.empty()) s << " (" << opt.budget_note << ")";
    const double finest =
        finest_resolution_within_budget(nm, opt.fill, opt.max_octree_mb, opt.coverage);
    BuildOptions at_finest = opt;
    at_finest.resolution = finest;
    if (double(estimate_octree(nm, at_finest).bytes) <= budget)
      s << "; the finest resolution that fits is --res " << finest;
    else
      s << "; even --res 1 does not fit";
    if (opt.budget_note.empty()) s << " (or raise --max-octree-mb)";
    throw Error(s.str());
  }
  if (opt.on_estimate) opt.on_estimate(est);
}

Octree build_octree(const Mesh& mesh, const BuildOptions& opt) {
  if (mesh.grid) return build_octree_from_grid(mesh, opt);
  const auto t_start = std::chrono::steady_clock::now();
  const uint32_t depth = depth_for_resolution(opt.resolution);
  if (!(opt.max_octree_mb > 0.0)) throw Error("the octree memory budget must be positive");
  validate_mesh(mesh);
  const NormalizedMesh nm = normalize_mesh(mesh);
  check_octree_budget(nm, opt);
  const double budget = opt.max_octree_mb * 1048576.0;
  const uint64_t max_codes = budget / 8.0 >= 1.8e19 ? UINT64_MAX : uint64_t(budget / 8.0);

  Octree tree;
  tree.fill = opt.fill;
  tree.file_center = nm.frame.center;
  tree.scale = nm.frame.scale;
  tree.header = octree_header_for(opt);
  OctreeHeader& h = tree.header;
  h.leaf_box = leaf_clip_box(nm.frame, h);
  const uint32_t cells = 1u << depth;

  // Vertices in cell units relative to the root's minimum corner (cell i spans [i, i + 1]).
  const double inv_res = 1.0 / h.resolution;
  std::vector<Vec3d> local(nm.positions.size());
  for (size_t i = 0; i < local.size(); ++i) local[i] = (nm.positions[i] - h.root_min) * inv_res;

  // Progress: the leaves and nodes take [0, 1], or [0, 0.5] when the coverage follows.
  const float share = opt.coverage ? 0.5f : 1.0f;
  auto report = [&](float f) {
    if (opt.progress) opt.progress(share * f);
  };

  // 1. Shell: every cell a triangle overlaps.
  const auto& tris = mesh.triangles;
  tbb::enumerable_thread_specific<std::vector<uint64_t>> per_thread;
  std::atomic<uint64_t> emitted{0};
  std::atomic<size_t> done{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, tris.size(), 2048),
                    [&](const tbb::blocked_range<size_t>& range) {
                      throw_if_cancelled(opt.cancel);
                      auto& out = per_thread.local();
                      const size_t before = out.size();
                      for (size_t i = range.begin(); i != range.end(); ++i) {
                        if ((i & 255) == 0) throw_if_cancelled(opt.cancel);
                        const auto& t = tris[i];
                        voxelize_triangle(local[t[0]], local[t[1]], local[t[2]], cells,
                                          [&](uint64_t code) { out.push_back(code); });
                      }
                      const uint64_t added = out.size() - before;
                      if (emitted.fetch_add(added) + added > max_codes)
                        throw Error("octree build exceeded the memory budget (--max-octree-mb)");
                      report(0.8f * float(done += range.size()) / float(tris.size()));
                    });
  std::vector<uint64_t> codes;
  codes.reserve(emitted.load());
  for (auto& v : per_thread) {
    codes.insert(codes.end(), v.begin(), v.end());
    std::vector<uint64_t>().swap(v);
  }

  // 2. Solid: add the interior.
  if (opt.fill == Fill::Solid) {
    std::vector<uint64_t> inside = interior_cells(nm, leaf_grid(h), opt.cancel);
    codes.insert(codes.end(), inside.begin(), inside.end());
  }
  throw_if_cancelled(opt.cancel);
  tbb::parallel_sort(codes.begin(), codes.end());
  codes.erase(std::unique(codes.begin(), codes.end()), codes.end());
  codes.shrink_to_fit();
  if (codes.empty()) throw Error(mesh.source + ": no leaf cells (empty mesh?)");
  if (codes.size() > 0xffffffffull) throw Error("too many leaves for 32-bit indices");
  report(0.9f);

  // 3. Levels bottom-up.
  build_levels(tree, std::move(codes));
  finish_octree(tree, nm, opt, t_start);
  return tree;
}

void build_levels(Octree& tree, std::vector<uint64_t>&& codes) {
  OctreeHeader& h = tree.header;
  const uint32_t depth = h.depth;
  // level[depth] are the leaves, level[l] the parents of level[l+1].
  h.leaf_count = uint32_t(codes.size());
  if (depth == 0) {
    tree.leaf_codes = std::move(codes);
    return;
  }
  std::vector<std::vector<uint64_t>> level(depth + 1);
  level[depth] = std::move(codes);
  for (int l = int(depth) - 1; l >= 0; --l) {
    const auto& below = level[l + 1];
    auto& here = level[l];
    for (uint64_t c : below) {
      const uint64_t p = c >> 3;
      if (here.empty() || here.back() != p) here.push_back(p);
    }
  }
  size_t total = 0;
  std::vector<size_t> offset(depth + 1, 0);
  for (uint32_t l = 0; l < depth; ++l) {
    offset[l] = total;
    total += level[l].size();
  }
  if (total > 0xffffffffull) throw Error("too many nodes for 32-bit indices");
  tree.nodes.assign(total, OctreeNode{0, 0, {0, 0, 0}});
  for (uint32_t l = 0; l < depth; ++l) {
    const auto& here = level[l];
    const auto& below = level[l + 1];
    const size_t child_base = (l + 1 == depth) ? 0 : offset[l + 1];
    size_t j = 0;  // walks `below`, which is grouped by parent in the same order
    for (size_t i = 0; i < here.size(); ++i) {
      OctreeNode& node = tree.nodes[offset[l] + i];
      node.first_child = uint32_t(child_base + j);
      while (j < below.size() && (below[j] >> 3) == here[i]) {
        node.child_mask |= uint8_t(1u << (below[j] & 7));
        ++j;
      }
    }
  }
  h.node_count = uint32_t(total);
  tree.leaf_codes = std::move(level[depth]);
  std::vector<std::vector<uint64_t>>().swap(level);
}

}  // namespace oc