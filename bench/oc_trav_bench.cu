// The traversal against its peer, NanoVDB's hierarchical DDA (Debian's libnanovdb-dev, used as a
// package: its headers, its HDDA, DDA, Ray, ReadAccessor and GridBuilder), over the same leaves,
// the same cameras and the same measure: one primary ray per pixel centre, the number of leaves
// it passes with t >= 0, one value written per pixel. One source for the CPU (TBB) and CUDA
// (nvcc); counts compared pixel by pixel. Not a test: it prints figures and never fails on time.
//
//   oc_trav_bench [--views bunny1024,bunny1080,dragon,dragon-solid] [--launches 50] [--cpu-size
//   640]
//                 [--cpu-repeats 5] [--no-gpu] [--no-cpu] [--json FILE]
#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridBuilder.h>
#include <nanovdb/util/HDDA.h>
#include <nanovdb/util/Ray.h>
#ifdef __CUDACC__

#include "octree/cuda/device_buffer.h"
#include "octree/cuda/launch.cuh"
#endif

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/render_job.h"
#include "base/check.h"
#include "octree/build.h"
#include "octree/traversal.h"
#include "octree/traversal_binary.h"
#include "octree/traversal_revelles.h"
#include "render/camera.h"
#include "render/pixel_tiles.h"

using namespace oc;
using nlohmann::json;

namespace {

// What a count kernel writes: leaves passed and loop steps, per pixel.
struct Out {
  uint32_t* count;
  uint32_t* steps;
};

struct CountOnly {
  uint32_t n = 0;
  OC_HD bool operator()(uint32_t, float, float, const uint32_t*) {
    ++n;
    return true;
  }
};

// kOurs: the renderers' traversal (the 64-tree, clipped to the header's leaf box); kBinary: the
// binary traversal it replaced (issue 19), same clip; kOursRootClip: the 64-tree clipped to the
// root cube; kOursOutlinedSetup: the set-up called instead of inlined (as the physical medium's
// kernel does).
// kSetupOnly: the set-up alone (inlined), no loop: what a ray costs before its first step.
enum OursVariant {
  kOurs = 0,
  kRevelles = 1,
  kOursOutlinedSetup = 2,
  kOursRootClip = 3,
  kBinary = 4,
  kSetupOnly = 5
};

// The pixel of launch index i: row-major (a warp is a 32 x 1 strip), or in the renderer's 8 x 4
// tiles (render/pixel_tiles.h). False: the tiled launch's padding.
OC_HD OC_INLINE bool pixel_of(uint32_t i, uint32_t w, uint32_t h, bool tiled, uint32_t& x,
                              uint32_t& y) {
  if (tiled) return tile_pixel(i, w, h, x, y);
  x = i % w;
  y = i / w;
  return true;
}
uint32_t launch_size(uint32_t w, uint32_t h, bool tiled) {
  return tiled ? uint32_t(tiled_launch_size(w, h)) : w * h;
}

template <int Variant, bool Tiled = false>
struct OursKernel {
  OctreeView tree;
  CameraFrame cam;
  Out out;
  static constexpr int variant = Variant;
  OC_HD void operator()(uint32_t i) const {
    uint32_t x, y;
    if (!pixel_of(i, uint32_t(cam.width), uint32_t(cam.height), Tiled, x, y)) return;
    const Ray ray = camera_ray(cam, int(x), int(y), 0.5f, 0.5f);
    CountOnly v;
    TraversalResult r;
    if (Variant == kOurs)
      r = traverse(tree, ray, 0.0f, oc_inf(), v);
    else if (Variant == kOursOutlinedSetup)
      r = traverse<Ray, CountOnly, true>(tree, ray, 0.0f, oc_inf(), v);
    else if (Variant == kOursRootClip)
      r = traverse<Ray, CountOnly, true, false>(tree, ray, 0.0f, oc_inf(), v);
    else if (Variant == kBinary)
      r = traverse_binary(tree, ray, 0.0f, oc_inf(), v);
    else if (Variant == kSetupOnly) {
      const RaySetup su = setup_ray<Ray, true>(tree.header, ray, 0.0f, oc_inf());
      r = TraversalResult{true, 0};
      v.n = su.hit ? su.cell[0] + su.cell[1] + su.cell[2] + uint32_t(su.t_end > 1.0f) : 0u;
    } else
      r = traverse_revelles(tree, ray, 0.0f, oc_inf(), v);
    const uint32_t pixel = y * uint32_t(cam.width) + x;
    out.count[pixel] = v.n;
    out.steps[pixel] = r.steps;
  }
};

using NanoRay = nanovdb::Ray<float>;

// NanoVDB's index-space ray for our camera ray: the same float ray mapped to voxel units
// (voxel (i, j, k) is our leaf (i, j, k)), direction normalised so t counts voxels.
OC_HD OC_INLINE NanoRay nano_ray(const Ray& ray, const Vec3d& root_min, double inv_res) {
  const nanovdb::Vec3f eye(float((double(ray.o.x) - root_min.x) * inv_res),
                           float((double(ray.o.y) - root_min.y) * inv_res),
                           float((double(ray.o.z) - root_min.z) * inv_res));
  nanovdb::Vec3f dir(ray.d.x, ray.d.y, ray.d.z);
  dir.normalize();
  return NanoRay(eye, dir, 0.0f, 3.0e38f);
}

enum NanoVariant { kHdda = 0, kDda = 1, kHddaFused = 2 };

// HDDA count: leap-frog empty nodes and tiles at their own size, voxel steps inside leaf nodes;
// after each step the size of what lies just past the crossing (probed a small Delta along the
// ray, as NanoVDB's TreeMarcher and firstActive probe) re-dimensions the HDDA.
template <class AccT>
OC_HD uint32_t nano_hdda_count(AccT& acc, const nanovdb::CoordBBox& bbox, NanoRay ray,
                               uint32_t& steps) {
  steps = 0;
  if (!ray.clip(bbox)) return 0;
  const float kDelta = 1e-4f;  // voxels
  nanovdb::Coord ijk = nanovdb::RoundDown<nanovdb::Coord>(ray(ray.t0() + kDelta));
  nanovdb::HDDA<NanoRay, nanovdb::Coord> hdda(ray, acc.getDim(ijk, ray));
  uint32_t n = 0;
  for (;;) {
    ++steps;
    if (hdda.dim() == 1 && acc.isActive(hdda.voxel())) ++n;
    if (!hdda.step()) break;
    ijk = nanovdb::RoundDown<nanovdb::Coord>(ray(hdda.time() + kDelta));
    hdda.update(ray, acc.getDim(ijk, ray));
  }
  return n;
}

// HDDA with one accessor query a step where it can: probeLeaf answers both "how big is what lies
// here" (a leaf node: voxel steps) and, from the leaf it returns, the voxel's state; only where no
// leaf node is found does the step ask getDim for the empty node's or tile's size.
template <class AccT>
OC_HD uint32_t nano_hdda_fused_count(AccT& acc, const nanovdb::CoordBBox& bbox, NanoRay ray,
                                     uint32_t& steps) {
  steps = 0;
  if (!ray.clip(bbox)) return 0;
  const float kDelta = 1e-4f;  // voxels
  nanovdb::Coord ijk = nanovdb::RoundDown<nanovdb::Coord>(ray(ray.t0() + kDelta));
  const auto* leaf = acc.probeLeaf(ijk);  // the leaf node last found, or null
  // A leaf node's size as getDim gives it (a leaf flagged to be skipped counts as its own size).
  auto leaf_dim = [](const auto* l) { return (l->flags() & 1u) ? 8 : 1; };
  nanovdb::HDDA<NanoRay, nanovdb::Coord> hdda(ray,
                                              leaf ? leaf_dim(leaf) : int(acc.getDim(ijk, ray)));
  uint32_t n = 0;
  for (;;) {
    ++steps;
    if (hdda.dim() == 1) {  // the voxel's state from the leaf node in hand where it holds it
      const nanovdb::Coord v = hdda.voxel();
      if (!(leaf && (v & ~7) == leaf->origin())) leaf = acc.probeLeaf(v);
      if (leaf && leaf->isActive(v)) ++n;
    }
    if (!hdda.step()) break;
    ijk = nanovdb::RoundDown<nanovdb::Coord>(ray(hdda.time() + kDelta));
    leaf = acc.probeLeaf(ijk);
    hdda.update(ray, leaf ? leaf_dim(leaf) : int(acc.getDim(ijk, ray)));
  }
  return n;
}

// Plain DDA at voxel level over the clipped ray, every voxel looked up through the accessor.
template <class AccT>
OC_HD uint32_t nano_dda_count(AccT& acc, const nanovdb::CoordBBox& bbox, NanoRay ray,
                              uint32_t& steps) {
  steps = 0;
  if (!ray.clip(bbox)) return 0;
  nanovdb::DDA<NanoRay, nanovdb::Coord, 1> dda(ray);
  uint32_t n = 0;
  do {
    ++steps;
    if (acc.isActive(dda.voxel())) ++n;
  } while (dda.step());
  return n;
}

template <int Variant, bool Tiled = false>
struct NanoKernel {
  const nanovdb::FloatGrid* grid;
  nanovdb::CoordBBox bbox;
  CameraFrame cam;
  Vec3d root_min;
  double inv_res;
  Out out;
  OC_HD void operator()(uint32_t i) const {
    uint32_t x, y;
    if (!pixel_of(i, uint32_t(cam.width), uint32_t(cam.height), Tiled, x, y)) return;
    const uint32_t pixel = y * uint32_t(cam.width) + x;
    const Ray ray = camera_ray(cam, int(x), int(y), 0.5f, 0.5f);
    auto acc = grid->getAccessor();
    uint32_t steps = 0;
    const NanoRay nr = nano_ray(ray, root_min, inv_res);
    out.count[pixel] = Variant == kHdda        ? nano_hdda_count(acc, bbox, nr, steps)
                       : Variant == kHddaFused ? nano_hdda_fused_count(acc, bbox, nr, steps)
                                               : nano_dda_count(acc, bbox, nr, steps);
    out.steps[pixel] = steps;
  }
};

template <class K>
void cpu_for(uint32_t n, const K& k) {
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 256),
                    [&](const tbb::blocked_range<uint32_t>& r) {
                      for (uint32_t i = r.begin(); i != r.end(); ++i) k(i);
                    });
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty()
             ? 0.0
             : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

struct ViewSpec {
  std::string name, scene;
  double res;
  int w, h;
  Fill fill = Fill::Shell;
};

struct Result {
  std::string who;
  double seconds = 0;  // median per launch
  int block = 0;
  std::vector<uint32_t> count, steps;
};

size_t differ(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  size_t n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}
double mean_of(const std::vector<uint32_t>& v) {
  double s = 0;
  for (uint32_t x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"octocloud traversal against NanoVDB's HDDA"};
  const char* env_assets = std::getenv("OCTOCLOUD_ASSETS");
  const std::string assets = env_assets ? env_assets : OC_ASSET_DIR;
  std::string views_arg = "bunny1024,bunny1080,dragon,dragon-solid", json_path;
  int launches = 50, cpu_size = 640, cpu_repeats = 5;
  bool no_gpu = false, no_cpu = false;
  app.add_option("--views", views_arg);
  app.add_option("--launches", launches);
  app.add_option("--cpu-size", cpu_size, "CPU image edge (square), the bunny view only");
  app.add_option("--cpu-repeats", cpu_repeats);
  app.add_flag("--no-gpu", no_gpu);
  app.add_flag("--no-cpu", no_cpu);
  app.add_option("--json", json_path);
  CLI11_PARSE(app, argc, argv);

  std::vector<ViewSpec> all = {
      {"bunny1024", assets + "/scenes/bunny.json", 0.02, 1024, 1024},
      {"bunny1080", assets + "/scenes/bunny.json", 0.02, 1920, 1080},
      {"dragon", assets + "/scenes/dragon.json", 0.005, 800, 600},
      {"dragon-solid", assets + "/scenes/dragon.json", 0.002, 1920, 1080, Fill::Solid}};
  json report = json::array();
  for (const ViewSpec& spec : all) {
    if (("," + views_arg + ",").find("," + spec.name + ",") == std::string::npos) continue;
    RenderJob job;
    load_scene_file(spec.scene, job);
    job.build.resolution = spec.res;
    job.build.fill = spec.fill;
    const Mesh mesh = load_mesh(job.model);
    const Octree tree = build_octree(mesh, job.build);
    const OctreeHeader& hd = tree.header;
    // NanoVDB grid over the same leaves: voxel (i, j, k) active (value 1) for our leaf (i, j, k).
    nanovdb::GridBuilder<float> builder(0.0f);
    {
      auto acc = builder.getAccessor();
      for (uint64_t code : tree.leaf_codes) {
        uint32_t x, y, z;
        morton_decode(code, x, y, z);
        acc.setValue(nanovdb::Coord(int(x), int(y), int(z)), 1.0f);
      }
    }
    // Host buffer; the GPU gets the same pointer-less block in one copy (what
    // CudaDeviceBuffer::deviceUpload does, without needing a device to build).
    auto handle = builder.getHandle<>(hd.resolution);
    const nanovdb::FloatGrid* host_grid = handle.grid<float>();
    OC_CHECK(host_grid != nullptr);
    const nanovdb::CoordBBox bbox = host_grid->tree().bbox();
    const double nano_bytes = double(handle.size());
    std::printf("\n== %s: r = %g, depth %u, %u leaves, %ux%u\n", spec.name.c_str(), hd.resolution,
                hd.depth, hd.leaf_count, spec.w, spec.h);
    const size_t binary_bytes =
        size_t(tree.brick_base) * sizeof(OctreeNode) + tree.bricks.size() * sizeof(OctreeBrick);
    std::printf(
        "memory: ours %zu B (%.2f B/leaf: %zu upper 64-tree nodes + %zu bricks, x 16), binary "
        "traversal %zu B (%.2f B/leaf), all binary nodes %zu B, NanoVDB %.0f B (%.1f B/leaf)\n",
        tree.traversal_bytes(), double(tree.traversal_bytes()) / hd.leaf_count, tree.upper64.size(),
        tree.bricks.size(), binary_bytes, double(binary_bytes) / hd.leaf_count, tree.bytes(),
        nano_bytes, nano_bytes / hd.leaf_count);
    json jv = {{"view", spec.name},
               {"leaves", hd.leaf_count},
               {"depth", hd.depth},
               {"bytes_ours", tree.traversal_bytes()},
               {"bytes_binary_traversal", binary_bytes},
               {"bytes_nanovdb", nano_bytes}};

    auto camera_for = [&](int w, int h) { return make_camera_frame(job.camera, w, h); };
    {  // The traversal's clip (issue 19's first check) against the exact box of the leaf cells.
      const CellBox &b = hd.leaf_box, e = tree.leaf_cells_box();
      const double n_cells = double(1u << hd.depth);
      auto volume = [&](const CellBox& c) {
        return 100.0 * double(c.hi[0] - c.lo[0]) * double(c.hi[1] - c.lo[1]) *
               double(c.hi[2] - c.lo[2]) / (n_cells * n_cells * n_cells);
      };
      std::printf(
          "leaf box (the clip): [%u, %u) x [%u, %u) x [%u, %u) of %u cells, %.1f%% of the root's "
          "volume; the leaves' exact box %.1f%%\n",
          b.lo[0], b.hi[0], b.lo[1], b.hi[1], b.lo[2], b.hi[2], 1u << hd.depth, volume(b),
          volume(e));
    }
    const double inv_res = 1.0 / hd.resolution;

    // ---- CPU --------------------------------------------------------------------------------
    if (!no_cpu) {
      const int cw = spec.name == "bunny1024" ? cpu_size : 0;
      if (cw > 0) {
        const CameraFrame cam = camera_for(cw, cw);
        const uint32_t n = uint32_t(cw) * uint32_t(cw);
        json jc = json::object();
        for (int threads : {1, 0}) {
          std::unique_ptr<tbb::global_control> limit;
          if (threads == 1)
            limit = std::make_unique<tbb::global_control>(
                tbb::global_control::max_allowed_parallelism, 1);
          struct CpuContender {
            const char* who;
            std::function<void(const Out&)> run;
          };
          const OctreeView view = tree.view();
          const std::vector<CpuContender> cpu_contenders = {
              {"ours (64-tree)",
               [&](const Out& o) {
                 cpu_for(n, OursKernel<kOurs>{view, cam, o});
               }},
              {"ours before (binary)",
               [&](const Out& o) {
                 cpu_for(n, OursKernel<kBinary>{view, cam, o});
               }},
              {"ours before (Revelles)",
               [&](const Out& o) {
                 cpu_for(n, OursKernel<kRevelles>{view, cam, o});
               }},
              {"NanoVDB HDDA",
               [&](const Out& o) {
                 cpu_for(n, NanoKernel<kHdda>{host_grid, bbox, cam, hd.root_min, inv_res, o});
               }},
              {"NanoVDB HDDA fused",
               [&](const Out& o) {
                 cpu_for(n, NanoKernel<kHddaFused>{host_grid, bbox, cam, hd.root_min, inv_res, o});
               }},
              {"NanoVDB DDA",
               [&](const Out& o) {
                 cpu_for(n, NanoKernel<kDda>{host_grid, bbox, cam, hd.root_min, inv_res, o});
               }},
              {"ours, root-cube clip",
               [&](const Out& o) {
                 cpu_for(n, OursKernel<kOursRootClip>{view, cam, o});
               }},
          };
          std::vector<Result> rs;
          for (const CpuContender& c : cpu_contenders) {
            Result res;
            res.count.resize(n);
            res.steps.resize(n);
            const Out out{res.count.data(), res.steps.data()};
            std::vector<double> secs;
            for (int rep = 0; rep <= cpu_repeats; ++rep) {
              const auto t0 = std::chrono::steady_clock::now();
              c.run(out);
              const double s =
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
              if (rep > 0) secs.push_back(s);  // the first is a warm-up
            }
            res.seconds = median(secs);
            res.who = c.who;
            rs.push_back(std::move(res));
          }
          const char* label = threads == 1 ? "1 thread" : "all threads";
          for (const Result& r : rs) {
            std::printf(
                "CPU %-11s %-24s %7.2f M rays/s  steps/ray %5.2f  mean count %.3f  pixels "
                "differing from ours %zu\n",
                label, r.who.c_str(), n / r.seconds * 1e-6, mean_of(r.steps), mean_of(r.count),
                differ(r.count, rs[0].count));
            jc[std::string(label) + ": " + r.who] = {{"mrays_per_s", n / r.seconds * 1e-6},
                                                     {"steps_per_ray", mean_of(r.steps)},
                                                     {"differ", differ(r.count, rs[0].count)}};
          }
          // Ours against the fastest NanoVDB kernel, and against the binary traversal, this run.
          const double best_nano = std::min({rs[3].seconds, rs[4].seconds, rs[5].seconds});
          std::printf("CPU %-11s ours / fastest NanoVDB %.2fx; 64-tree / binary %.2fx\n", label,
                      best_nano / rs[0].seconds, rs[1].seconds / rs[0].seconds);
          jc[std::string(label) + ": ours / fastest NanoVDB"] = best_nano / rs[0].seconds;
          jc[std::string(label) + ": 64-tree / binary"] = rs[1].seconds / rs[0].seconds;
        }
        jv["cpu"] = jc;
      }
    }

#ifdef __CUDACC__
    // ---- CUDA -------------------------------------------------------------------------------
    int devices = 0;
    if (!no_gpu && cudaGetDeviceCount(&devices) == cudaSuccess && devices > 0) {
      cudaDeviceProp prop{};
      CUDA_CHECK(cudaGetDeviceProperties(&prop, 0));
      DeviceBuffer<uint8_t> d_grid;
      d_grid.upload(handle.data(), handle.size(), "the NanoVDB grid");
      const nanovdb::FloatGrid* dev_grid =
          reinterpret_cast<const nanovdb::FloatGrid*>(d_grid.get());
      DeviceBuffer<OctreeNode> d_nodes;
      DeviceBuffer<OctreeBrick> d_bricks, d_upper;
      DeviceBuffer<OctreeNode> d_all_nodes;
      d_nodes.upload(tree.nodes.data(), tree.brick_base, "nodes");
      d_bricks.upload(tree.bricks.data(), tree.bricks.size(), "bricks");
      if (!tree.upper64.empty()) d_upper.upload(tree.upper64.data(), tree.upper64.size(), "upper");
      d_all_nodes.upload(tree.nodes.data(), tree.nodes.size(), "all nodes");
      const OctreeView dview{hd, d_nodes.get(), d_bricks.get(), tree.brick_base, d_upper.get()};
      const OctreeView dview_all{hd, d_all_nodes.get(), nullptr, 0};
      const CameraFrame cam = camera_for(spec.w, spec.h);
      const uint32_t n = uint32_t(spec.w) * uint32_t(spec.h);
      DeviceBuffer<uint32_t> d_count, d_steps;
      d_count.resize(n, "counts");
      d_steps.resize(n, "steps");
      const Out out{d_count.get(), d_steps.get()};
      cudaEvent_t e0, e1;
      CUDA_CHECK(cudaEventCreate(&e0));
      CUDA_CHECK(cudaEventCreate(&e1));
      // Each contender: its name, whether it is NanoVDB's, and its launch (row-major pixels, or
      // 8 x 4 tiles a warp). The first is the renderers' traversal (the reference of the counts).
      const uint32_t n_tiled = launch_size(uint32_t(spec.w), uint32_t(spec.h), true);
      struct Contender {
        const char* who;
        bool nano;
        std::function<void(int)> launch;
      };
      auto ours = [&](auto kernel, bool tiled, const char* what) {
        return [=](int b) { cuda_parallel_for(tiled ? n_tiled : n, kernel, b, nullptr, what); };
      };
      const std::vector<Contender> contenders = {
          {"ours (64-tree), 8x4 tiles", false,
           ours(OursKernel<kOurs, true>{dview, cam, out}, true, "ours tiles")},
          {"ours (64-tree), rows", false, ours(OursKernel<kOurs>{dview, cam, out}, false, "ours")},
          {"ours, set-up called, tiles", false,
           ours(OursKernel<kOursOutlinedSetup, true>{dview, cam, out}, true, "ours outlined")},
          {"ours, root-cube clip, tiles", false,
           ours(OursKernel<kOursRootClip, true>{dview, cam, out}, true, "ours root clip")},
          {"before: binary, tiles", false,
           ours(OursKernel<kBinary, true>{dview, cam, out}, true, "binary tiles")},
          {"before: binary, rows", false,
           ours(OursKernel<kBinary>{dview, cam, out}, false, "binary")},
          {"set-up only (no loop), tiles", false,
           ours(OursKernel<kSetupOnly, true>{dview, cam, out}, true, "set-up only")},
          {"before: Revelles", false,
           ours(OursKernel<kRevelles>{dview_all, cam, out}, false, "revelles")},
          {"NanoVDB HDDA", true,
           ours(NanoKernel<kHdda>{dev_grid, bbox, cam, hd.root_min, inv_res, out}, false, "hdda")},
          {"NanoVDB HDDA, tiles", true,
           ours(NanoKernel<kHdda, true>{dev_grid, bbox, cam, hd.root_min, inv_res, out}, true,
                "hdda tiles")},
          {"NanoVDB HDDA fused", true,
           ours(NanoKernel<kHddaFused>{dev_grid, bbox, cam, hd.root_min, inv_res, out}, false,
                "hdda fused")},
          {"NanoVDB HDDA fused, tiles", true,
           ours(NanoKernel<kHddaFused, true>{dev_grid, bbox, cam, hd.root_min, inv_res, out}, true,
                "hdda fused tiles")},
          {"NanoVDB DDA", true,
           ours(NanoKernel<kDda>{dev_grid, bbox, cam, hd.root_min, inv_res, out}, false, "dda")},
          {"NanoVDB DDA, tiles", true,
           ours(NanoKernel<kDda, true>{dev_grid, bbox, cam, hd.root_min, inv_res, out}, true,
                "dda tiles")},
      };
      std::vector<Result> rs;
      for (const Contender& c : contenders) {
        Result best;
        for (int block : {64, 128, 256}) {
          auto launch = [&]() { c.launch(block); };
          for (int i = 0; i < 3; ++i) launch();
          CUDA_CHECK(cudaDeviceSynchronize());
          std::vector<double> secs;
          for (int i = 0; i < launches; ++i) {
            CUDA_CHECK(cudaEventRecord(e0));
            launch();
            CUDA_CHECK(cudaEventRecord(e1));
            CUDA_CHECK(cudaEventSynchronize(e1));
            float ms = 0;
            CUDA_CHECK(cudaEventElapsedTime(&ms, e0, e1));
            secs.push_back(ms * 1e-3);
          }
          const double s = median(secs);
          if (best.block == 0 || s < best.seconds) {
            best.seconds = s;
            best.block = block;
          }
        }
        // Counts of the best block's kernel (identical for every block).
        best.count.resize(n);
        best.steps.resize(n);
        CUDA_CHECK(cudaMemcpy(best.count.data(), d_count.get(), n * 4, cudaMemcpyDeviceToHost));
        CUDA_CHECK(cudaMemcpy(best.steps.data(), d_steps.get(), n * 4, cudaMemcpyDeviceToHost));
        best.who = c.who;
        rs.push_back(std::move(best));
      }
      // The CPU reference of ours at this size, for the bit-identity check.
      std::vector<uint32_t> cpu_count(n), cpu_steps(n);
      cpu_for(n, OursKernel<kOurs>{tree.view(), cam, Out{cpu_count.data(), cpu_steps.data()}});
      json jg = json::object();
      std::printf("GPU %s, median of %d launches, best block of 64/128/256:\n", prop.name,
                  launches);
      for (const Result& r : rs) {
        std::printf(
            "  %-28s %7.3f G rays/s (block %3d, %8.1f us)  steps/ray %5.2f  mean count %.3f  "
            "pixels differing from ours %zu\n",
            r.who.c_str(), n / r.seconds * 1e-9, r.block, r.seconds * 1e6, mean_of(r.steps),
            mean_of(r.count), differ(r.count, rs[0].count));
        jg[r.who] = {{"grays_per_s", n / r.seconds * 1e-9},
                     {"block", r.block},
                     {"steps_per_ray", mean_of(r.steps)},
                     {"mean_count", mean_of(r.count)},
                     {"differ", differ(r.count, rs[0].count)}};
      }
      // The fastest of ours and of NanoVDB's, and the 64-tree against the binary traversal.
      size_t best_ours = 0, best_nano = 0;
      bool any_nano = false;
      for (size_t i = 0; i < rs.size(); ++i) {
        if (contenders[i].nano) {
          if (!any_nano || rs[i].seconds < rs[best_nano].seconds) best_nano = i;
          any_nano = true;
        } else if (i < 4 && rs[i].seconds < rs[best_ours].seconds) {
          best_ours = i;  // the 64-tree's variants only
        }
      }
      const double vs_nano = rs[best_nano].seconds / rs[best_ours].seconds;
      const double vs_binary = rs[4].seconds / rs[0].seconds;
      std::printf(
          "  fastest ours (%s) / fastest NanoVDB (%s): %.2fx; 64-tree / binary (both tiled): "
          "%.2fx; ours GPU counts equal to ours CPU: %s (steps too: %s)\n",
          rs[best_ours].who.c_str(), rs[best_nano].who.c_str(), vs_nano, vs_binary,
          differ(cpu_count, rs[0].count) == 0 ? "yes" : "NO",
          differ(cpu_steps, rs[0].steps) == 0 ? "yes" : "NO");
      jg["ours_vs_fastest_nanovdb"] = vs_nano;
      jg["fastest_ours"] = rs[best_ours].who;
      jg["fastest_nanovdb"] = rs[best_nano].who;
      jg["tree64_vs_binary"] = vs_binary;
      jg["gpu_equals_cpu"] = differ(cpu_count, rs[0].count) == 0;
      jg["device"] = prop.name;
      jv["gpu"] = jg;
      cudaEventDestroy(e0);
      cudaEventDestroy(e1);
    }
#endif
    report.push_back(jv);
  }
  if (!json_path.empty()) std::ofstream(json_path) << report.dump(2) << "\n";
  return 0;
}
