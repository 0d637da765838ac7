// The octree build as data-parallel steps over an executor, written once: the CPU executor
// (octree/build_pipeline_cpu.h, TBB over host memory) proves it equal to the CPU builder
// (octree/build.cpp) here, the CUDA executor (octree/cuda/octree_build_cuda.h, launches and CUB
// over device memory) runs it on the GPU and leaves the result there. Host code (the kernels of
// octree/build_kernels.h run on the executor). The steps:
//   1. vertices to cell units; every triangle's overlapped cells (count, scan, emit);
//   2. solid: per axis, the crossings of the triangles with the cell-centre columns (count, scan,
//      emit), sorted by (column, depth), the columns' votes into a grid over the mesh's box, the
//      majority's cells compacted into codes;
//   3. radix sort and unique of the codes: the leaves;
//   4. the levels bottom-up (each the runs of codes >> 3 of the one below), then the node array
//      level by level, root first; the bricks (runs of leaf codes >> 6);
//   5. coverage: per axis the crossings of the sub-cell columns, sorted, and per leaf its 16
//      sub-cell columns looked up, voting into the leaf's state; then the values.
//
// An Exec provides (memory of its kind: host for the CPU, device for CUDA):
//   template <class T> using Buffer = ...;  resize(count, what), release(), get(), size(), swap()
//   void for_each(uint32_t n, const Kernel& k, const char* what);     k(i) for i < n
//   uint64_t exclusive_scan(const In* in, Out* out, uint32_t n);  returns the total; In uint8_t
//       or uint32_t, Out uint32_t (for totals below 2^32) or uint64_t
//   void sort_keys(Buffer<uint64_t>& keys, uint32_t n, int end_bit);  ascending, in place
//   void sort_pairs(Buffer<uint64_t>& keys, Buffer<uint64_t>& values, uint32_t n, int end_bit);
//       stable by key, in place
//   void upload(Buffer<T>&, const T* host, size_t count, const char* what)
//   void download(const Buffer<T>&, T* host, size_t count)            to host memory (waits)
//   uint64_t sort_scratch_bytes(uint32_t n, bool pairs)                what a sort allocates
#pragma once

#include <algorithm>
#include <atomic>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/check.h"
#include "mesh/mesh.h"
#include "octree/build.h"
#include "octree/build_kernels.h"
#include "octree/tree64.h"

namespace oc {

// A step of the pipeline would go over the memory budget (nothing of it was allocated).
class BuildBudgetError : public Error {
 public:
  using Error::Error;
};

// The pipeline's memory, charged before each allocation against BuildOptions::max_octree_mb.
class BuildBudget {
 public:
  // note: what set the budget, for the message ("" : --max-octree-mb).
  BuildBudget(double max_mb, std::string note)
      : limit_(max_mb * 1048576.0), note_(note.empty() ? "--max-octree-mb" : std::move(note)) {}
  void charge(uint64_t bytes, const char* what) {
    if (double(live_ + bytes) > limit_) {
      std::ostringstream s;
      s.precision(1);
      s << std::fixed << "octree build exceeded the memory budget (" << note_ << "): " << what
        << " needs " << double(bytes) / 1048576.0 << " MiB with " << double(live_) / 1048576.0
        << " MiB in use, over " << limit_ / 1048576.0 << " MiB";
      throw BuildBudgetError(s.str());
    }
    live_ += bytes;
    peak_ = std::max(peak_, live_);
  }
  void release(uint64_t bytes) { live_ -= std::min(live_, bytes); }
  uint64_t peak() const { return peak_; }

 private:
  double limit_;
  std::string note_;
  uint64_t live_ = 0, peak_ = 0;
};

// A buffer of the executor's kind whose bytes are charged to the budget while allocated.
template <class Exec, class T>
class BudgetBuffer {
 public:
  explicit BudgetBuffer(BuildBudget& budget) : budget_(&budget) {}
  BudgetBuffer(const BudgetBuffer&) = delete;
  BudgetBuffer& operator=(const BudgetBuffer&) = delete;
  ~BudgetBuffer() { release(); }
  void allocate(uint64_t count, const char* what) {
    release();
    if (count > 0xffffffffull)
      throw Error(std::string("too many elements for 32-bit indices: ") + what);
    budget_->charge(count * sizeof(T), what);
    charged_ = count * sizeof(T);
    buf_.resize(size_t(count), what);
  }
  void release() {
    buf_.release();
    budget_->release(charged_);
    charged_ = 0;
  }
  T* get() const { return buf_.get(); }
  typename Exec::template Buffer<T>& raw() { return buf_; }
  // Hands the storage over (the budget no longer counts it).
  void take(typename Exec::template Buffer<T>& out) {
    out.swap(buf_);
    buf_.release();
    budget_->release(charged_);
    charged_ = 0;
  }

 private:
  BuildBudget* budget_;
  typename Exec::template Buffer<T> buf_;
  uint64_t charged_ = 0;
};

// The mesh in the executor's memory (uploaded once, reused by every rebuild) and its frame.
template <class Exec>
struct PipelineMesh {
  typename Exec::template Buffer<Vec3> positions;  // file units
  typename Exec::template Buffer<uint32_t> tris;   // 3 vertex indices a triangle
  uint32_t vertex_count = 0, triangle_count = 0;
  MeshFrame frame;
  std::string source;

  void upload(Exec& ex, const Mesh& mesh) {
    validate_mesh(mesh);
    frame = mesh_frame(mesh);
    source = mesh.source;
    if (mesh.positions.size() > 0xffffffffull || mesh.triangles.size() > 0x55555555ull)
      throw Error(mesh.source + ": too many vertices or triangles for 32-bit indices");
    vertex_count = uint32_t(mesh.positions.size());
    triangle_count = uint32_t(mesh.triangles.size());
    ex.upload(positions, mesh.positions.data(), mesh.positions.size(), "the mesh's vertices");
    static_assert(sizeof(std::array<uint32_t, 3>) == 12, "triangles are 3 packed indices");
    ex.upload(tris, reinterpret_cast<const uint32_t*>(mesh.triangles.data()),
              mesh.triangles.size() * 3, "the mesh's triangles");
  }
};

// The finished octree in the executor's memory: what the renderer reads, left where it was built.
template <class Exec>
struct PipelineOctree {
  OctreeHeader header;
  Fill fill = Fill::Shell;
  uint32_t brick_base = 0;
  uint32_t brick_count = 0;
  Vec3d file_center{};
  double scale = 1.0;
  uint64_t peak_bytes = 0;                              // the build's peak, budget accounting
  typename Exec::template Buffer<OctreeNode> nodes;     // header.node_count
  typename Exec::template Buffer<uint64_t> leaf_codes;  // header.leaf_count
  typename Exec::template Buffer<OctreeBrick> bricks;   // brick_count
  typename Exec::template Buffer<OctreeBrick> upper64;  // upper64_count (octree/tree64.h)
  uint32_t upper64_count = 0;
  typename Exec::template Buffer<uint8_t> coverage;  // leaf_count, or empty
  bool has_coverage = false;

  PipelineOctree() = default;
  PipelineOctree(const PipelineOctree&) = delete;
  PipelineOctree(PipelineOctree&& o) noexcept { swap(o); }
  PipelineOctree& operator=(PipelineOctree&& o) noexcept {
    PipelineOctree t(std::move(o));
    swap(t);
    return *this;
  }
  void swap(PipelineOctree& o) noexcept {
    std::swap(header, o.header);
    std::swap(fill, o.fill);
    std::swap(brick_base, o.brick_base);
    std::swap(brick_count, o.brick_count);
    std::swap(file_center, o.file_center);
    std::swap(scale, o.scale);
    std::swap(peak_bytes, o.peak_bytes);
    std::swap(has_coverage, o.has_coverage);
    nodes.swap(o.nodes);
    leaf_codes.swap(o.leaf_codes);
    bricks.swap(o.bricks);
    upper64.swap(o.upper64);
    std::swap(upper64_count, o.upper64_count);
    coverage.swap(o.coverage);
  }

  OctreeView view() const {
    return OctreeView{header, nodes.get(), bricks.get(), brick_base, upper64.get()};
  }
};

namespace pipeline_detail {

inline void throw_if_cancelled(const BuildOptions& opt) {
  if (opt.cancel && opt.cancel->load(std::memory_order_relaxed))
    throw Error("octree build cancelled");
}

inline uint32_t checked_u32(uint64_t n, const char* what) {
  if (n > 0xffffffffull) throw Error(std::string("too many ") + what + " for 32-bit indices");
  return uint32_t(n);
}

// Lattice box (cells [lo, hi] inclusive, clamped to [0, cells * k)) of the mesh with k
// subdivisions: make_lattice's box. The transform file -> lattice is monotonic in each
// coordinate (each rounded operation is), so the box of the transformed vertices is the
// transform of the file box.
inline void lattice_box(const MeshFrame& f, const OctreeHeader& h, double k, int64_t lo[3],
                        int64_t hi[3]) {
  Vec3d l, u;
  mesh_box_in_cells(f, h, k, l, u);
  const int64_t cells = int64_t(1u << h.depth) * int64_t(k);
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max<int64_t>(0, int64_t(std::floor(l[a])));
    hi[a] = std::min<int64_t>(cells - 1, int64_t(std::floor(u[a])));
  }
}

// Runs of (keys >> shift) in sorted keys[0, n): their keys (when run_keys is given) and starts
// (runs + 1 entries, the last n). Returns the run count.
template <class Exec>
uint32_t runs_of(Exec& ex, BuildBudget& budget, const uint64_t* keys, uint32_t n, uint32_t shift,
                 BudgetBuffer<Exec, uint64_t>* run_keys, BudgetBuffer<Exec, uint32_t>& starts,
                 const char* what) {
  BudgetBuffer<Exec, uint32_t> flags(budget);
  BudgetBuffer<Exec, uint32_t> index(budget);
  flags.allocate(n, "run flags");
  index.allocate(n, "run indices");
  ex.for_each(n, RunStartKernel{keys, shift, flags.get()}, "run starts");
  const uint32_t runs = checked_u32(ex.exclusive_scan(flags.get(), index.get(), n), what);
  if (run_keys) run_keys->allocate(runs, what);
  starts.allocate(uint64_t(runs) + 1, what);
  ex.for_each(n,
              RunScatterKernel{keys, shift, n, flags.get(), index.get(),
                               run_keys ? run_keys->get() : nullptr, starts.get()},
              "run scatter");
  return runs;
}

// Every crossing of the lattice (k subdivisions) columns along w, sorted by (column, depth),
// grouped by column: column keys (unique, sorted), starts, depths (ordered_bits). Returns the
// number of crossed columns.
template <class Exec>
uint32_t sorted_crossings(Exec& ex, BuildBudget& budget, const CrossingSetup& setup,
                          uint32_t triangles, BudgetBuffer<Exec, uint64_t>& column_keys,
                          BudgetBuffer<Exec, uint32_t>& starts,
                          BudgetBuffer<Exec, uint64_t>& depths) {
  uint32_t n = 0;
  BudgetBuffer<Exec, uint64_t> columns(budget);
  {
    BudgetBuffer<Exec, uint32_t> counts(budget);
    BudgetBuffer<Exec, uint64_t> offsets(budget);
    counts.allocate(triangles, "crossing counts");
    offsets.allocate(triangles, "crossing offsets");
    ex.for_each(triangles, CrossingCountKernel{setup, counts.get()}, "crossing count");
    n = checked_u32(ex.exclusive_scan(counts.get(), offsets.get(), triangles), "crossings");
    counts.release();
    columns.allocate(n, "the crossings' columns");
    depths.allocate(n, "the crossings' depths");
    ex.for_each(triangles, CrossingEmitKernel{setup, offsets.get(), columns.get(), depths.get()},
                "crossing emit");
  }
  if (n == 0) {
    starts.allocate(1, "column starts");
    column_keys.allocate(0, "column keys");
    return 0;
  }
  // (column, depth) order: a stable sort by depth, then a stable sort by column.
  budget.charge(ex.sort_scratch_bytes(n, true), "the crossings' sort");
  ex.sort_pairs(depths.raw(), columns.raw(), n, 64);
  ex.sort_pairs(columns.raw(), depths.raw(), n, kColumnKeyBits);
  budget.release(ex.sort_scratch_bytes(n, true));
  return runs_of(ex, budget, columns.get(), n, 0, &column_keys, starts, "crossed columns");
}

}  // namespace pipeline_detail

// Builds the octree of `mesh` (in the executor's memory) with `opt` (resolution, fill, coverage,
// memory budget, cancel; progress is reported per step). The result equals build_octree's to the
// byte (header, nodes, leaf codes, bricks, coverage). Throws oc::Error for bad options, an
// estimate or a step over the budget, no leaves, or cancellation.
// `estimate_first`: run check_octree_budget (host work over the mesh, the CPU builder's exact
// refusal) before anything is allocated; callers that checked the same options already pass false.
template <class Exec>
PipelineOctree<Exec> build_octree_pipeline(Exec& ex, const PipelineMesh<Exec>& mesh,
                                           const Mesh& host_mesh, const BuildOptions& opt,
                                           bool estimate_first = true) {
  using namespace pipeline_detail;
  const OctreeHeader base = octree_header_for(opt);
  if (!(opt.max_octree_mb > 0.0)) throw Error("the octree memory budget must be positive");
  if (estimate_first) check_octree_budget(normalize_mesh(host_mesh), opt);
  BuildBudget budget(opt.max_octree_mb, opt.budget_note);
  auto report = [&](float f) {
    if (opt.progress) opt.progress(f);
  };
  PipelineOctree<Exec> out;
  out.header = base;
  out.fill = opt.fill;
  out.file_center = mesh.frame.center;
  out.scale = mesh.frame.scale;
  OctreeHeader& h = out.header;
  h.leaf_box = leaf_clip_box(mesh.frame, h);
  const uint32_t depth = h.depth, cells = 1u << depth;
  const uint32_t tri_count = mesh.triangle_count;

  // 1. Vertices in cell units, and the shell's cell count.
  BudgetBuffer<Exec, Vec3d> local(budget);
  local.allocate(mesh.vertex_count, "the vertices in cell units");
  ex.for_each(mesh.vertex_count,
              LocalVerticesKernel{mesh.positions.get(), mesh.frame.center, mesh.frame.scale,
                                  h.root_min, 1.0 / h.resolution, local.get()},
              "vertices to cell units");
  BudgetBuffer<Exec, uint64_t> shell_offsets(budget);
  uint64_t shell = 0;
  {
    BudgetBuffer<Exec, uint32_t> counts(budget);
    counts.allocate(tri_count, "the shell's counts");
    shell_offsets.allocate(tri_count, "the shell's offsets");
    ex.for_each(tri_count, ShellCountKernel{local.get(), mesh.tris.get(), cells, counts.get()},
                "shell count");
    shell = ex.exclusive_scan(counts.get(), shell_offsets.get(), tri_count);
  }
  throw_if_cancelled(opt);
  report(0.1f);

  // 2. Solid: the interior cells by the column vote over the mesh's box.
  BudgetBuffer<Exec, uint64_t> codes(budget);
  uint64_t interior = 0;
  if (opt.fill == Fill::Solid) {
    VoteGrid grid;
    int64_t lo[3], hi[3];
    lattice_box(mesh.frame, h, 1.0, lo, hi);
    uint64_t box = 1;
    for (int a = 0; a < 3; ++a) {
      grid.lo[a] = lo[a];
      grid.n[a] = std::max<int64_t>(hi[a] - lo[a] + 1, 0);
      box *= uint64_t(grid.n[a]);
    }
    const uint32_t box_cells = checked_u32(box, "cells in the solid fill's box");
    BudgetBuffer<Exec, uint8_t> votes(budget);
    votes.allocate(box_cells, "the solid fill's vote grid");
    grid.votes = votes.get();
    ex.for_each(box_cells, VoteInitKernel{votes.get()}, "vote init");
    for (int w = 0; w < 3; ++w) {
      throw_if_cancelled(opt);
      CrossingSetup setup{local.get(), mesh.tris.get(),       1.0,
                          w,           {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
      BudgetBuffer<Exec, uint64_t> keys(budget), depths(budget);
      BudgetBuffer<Exec, uint32_t> starts(budget);
      const uint32_t columns = sorted_crossings(ex, budget, setup, tri_count, keys, starts, depths);
      ex.for_each(columns, SolidColumnVoteKernel{grid, w, keys.get(), starts.get(), depths.get()},
                  "solid column votes");
    }
    BudgetBuffer<Exec, uint32_t> index(budget);
    index.allocate(box_cells, "the interior indices");
    ex.for_each(box_cells, InteriorFlagKernel{votes.get()}, "interior flags");
    interior = ex.exclusive_scan(votes.get(), index.get(), box_cells);
    codes.allocate(shell + interior, "the leaf codes before sorting");
    ex.for_each(box_cells, InteriorEmitKernel{grid, votes.get(), index.get(), codes.get() + shell},
                "interior emit");
  } else {
    codes.allocate(shell, "the leaf codes before sorting");
  }
  ex.for_each(
      tri_count,
      ShellEmitKernel{local.get(), mesh.tris.get(), cells, shell_offsets.get(), codes.get()},
      "shell emit");
  shell_offsets.release();
  throw_if_cancelled(opt);
  report(0.4f);

  // 3. The leaves: sorted, unique codes.
  const uint32_t emitted = checked_u32(shell + interior, "leaf codes before sorting");
  if (emitted == 0) throw Error(mesh.source + ": no leaf cells (empty mesh?)");
  budget.charge(ex.sort_scratch_bytes(emitted, false), "the leaf codes' sort");
  ex.sort_keys(codes.raw(), emitted, std::max(1, int(3 * depth)));
  budget.release(ex.sort_scratch_bytes(emitted, false));
  std::vector<std::unique_ptr<BudgetBuffer<Exec, uint64_t>>> level;  // level[l]: codes at level l
  std::vector<std::unique_ptr<BudgetBuffer<Exec, uint32_t>>> first;  // first[l]: child runs
  for (uint32_t l = 0; l <= depth; ++l) {
    level.push_back(std::make_unique<BudgetBuffer<Exec, uint64_t>>(budget));
    first.push_back(std::make_unique<BudgetBuffer<Exec, uint32_t>>(budget));
  }
  std::vector<uint32_t> count(depth + 1, 0);
  {
    BudgetBuffer<Exec, uint32_t> unused(budget);
    count[depth] =
        runs_of(ex, budget, codes.get(), emitted, 0, level[depth].get(), unused, "leaves");
  }
  codes.release();
  h.leaf_count = count[depth];
  report(0.6f);

  // 4. Levels bottom-up, then the nodes root first, then the bricks.
  for (int l = int(depth) - 1; l >= 0; --l)
    count[l] = runs_of(ex, budget, level[l + 1]->get(), count[l + 1], 3, level[l].get(), *first[l],
                       "nodes");
  std::vector<uint64_t> offset(depth + 1, 0);
  uint64_t total = 0;
  for (uint32_t l = 0; l < depth; ++l) {
    offset[l] = total;
    total += count[l];
  }
  h.node_count = checked_u32(total, "nodes");
  BudgetBuffer<Exec, OctreeNode> nodes(budget);
  nodes.allocate(total, "the node array");
  for (uint32_t l = 0; l < depth; ++l) {
    const uint32_t child_base = (l + 1 == depth) ? 0 : uint32_t(offset[l + 1]);
    ex.for_each(
        count[l],
        NodeLevelKernel{level[l + 1]->get(), first[l]->get(), child_base, nodes.get() + offset[l]},
        "node level");
  }
  for (uint32_t l = 0; l < depth; ++l) {
    level[l]->release();
    first[l]->release();
  }
  level[depth]->take(out.leaf_codes);
  BudgetBuffer<Exec, uint32_t> brick_first(budget);
  if (depth >= 2) {
    out.brick_base = uint32_t(offset[depth - 2]);
    out.brick_count = runs_of<Exec>(ex, budget, out.leaf_codes.get(), h.leaf_count, 6, nullptr,
                                    brick_first, "bricks");
  } else {
    out.brick_base = 0;
    out.brick_count = 1;
    const uint32_t host_first[2] = {0, h.leaf_count};
    brick_first.allocate(2, "brick starts");
    ex.upload(brick_first.raw(), host_first, 2, "brick starts");
  }
  BudgetBuffer<Exec, OctreeBrick> bricks(budget);
  bricks.allocate(out.brick_count, "the bricks");
  ex.for_each(out.brick_count, BrickKernel{out.leaf_codes.get(), brick_first.get(), bricks.get()},
              "bricks");
  brick_first.release();
  {  // The 64-tree's levels above the bricks, from the binary nodes (octree/tree64.h).
    const std::vector<uint64_t> counts(count.begin(), count.end());
    uint32_t total64 = 0;
    const std::vector<Upper64Level> levels64 =
        upper64_levels(depth, offset, counts, out.brick_base, total64);
    BudgetBuffer<Exec, OctreeBrick> upper(budget);
    if (total64 > 0) {
      upper.allocate(total64, "the 64-tree's upper levels");
      for (const Upper64Level& L : levels64)
        ex.for_each(L.count, Upper64Kernel{nodes.get(), L, upper.get()}, "64-tree level");
    }
    out.upper64_count = total64;
    upper.take(out.upper64);
  }
  throw_if_cancelled(opt);
  report(opt.coverage ? 0.7f : 1.0f);

  // 5. Coverage of the leaves.
  if (opt.coverage) {
    const double k = double(kCoverageSubdivisions);
    int64_t lo[3], hi[3];
    lattice_box(mesh.frame, h, k, lo, hi);
    BudgetBuffer<Exec, LeafVotes> votes(budget);
    votes.allocate(h.leaf_count, "the coverage votes");
    for (int w = 0; w < 3; ++w) {
      throw_if_cancelled(opt);
      CrossingSetup setup{local.get(), mesh.tris.get(),       k,
                          w,           {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
      BudgetBuffer<Exec, uint64_t> keys(budget), depths(budget);
      BudgetBuffer<Exec, uint32_t> starts(budget);
      const uint32_t columns = sorted_crossings(ex, budget, setup, tri_count, keys, starts, depths);
      ex.for_each(h.leaf_count,
                  CoverageAxisKernel{out.leaf_codes.get(), w, keys.get(), columns, starts.get(),
                                     depths.get(), votes.get()},
                  "coverage axis");
    }
    BudgetBuffer<Exec, uint8_t> coverage(budget);
    coverage.allocate(h.leaf_count, "the leaf coverage");
    ex.for_each(h.leaf_count, CoverageValueKernel{votes.get(), coverage.get()}, "coverage values");
    coverage.take(out.coverage);
    out.has_coverage = true;
  }
  nodes.take(out.nodes);
  bricks.take(out.bricks);
  out.peak_bytes = budget.peak();
  report(1.0f);
  return out;
}

// The octree in host memory (for tests, the wireframe and exports): one copy of each array.
template <class Exec>
Octree download_octree(Exec& ex, const PipelineOctree<Exec>& t) {
  Octree o;
  o.header = t.header;
  o.fill = t.fill;
  o.brick_base = t.brick_base;
  o.file_center = t.file_center;
  o.scale = t.scale;
  o.nodes.resize(t.header.node_count);
  o.leaf_codes.resize(t.header.leaf_count);
  o.bricks.resize(t.brick_count);
  o.upper64.resize(t.upper64_count);
  ex.download(t.nodes, o.nodes.data(), o.nodes.size());
  ex.download(t.leaf_codes, o.leaf_codes.data(), o.leaf_codes.size());
  ex.download(t.bricks, o.bricks.data(), o.bricks.size());
  if (t.upper64_count > 0) ex.download(t.upper64, o.upper64.data(), o.upper64.size());
  if (t.has_coverage) {
    o.coverage.resize(t.header.leaf_count);
    ex.download(t.coverage, o.coverage.data(), o.coverage.size());
  }
  return o;
}

}  // namespace oc
