// GPU octree build time (octree/cuda/octree_build_cuda.h) against the CPU builder: per model,
// resolution and fill, the device time by CUDA events (median and minimum of --repeats builds
// after --warmup), the wall time of a rebuild as the viewer does it (the estimate skipped, the
// result left on the device), the same with the CPU builder's estimate first, the CPU builder's
// time (median of 3), and whether the two octrees are identical byte for byte. Prints a table.
//   oc_gpu_build_bench [--model PATH] [--res 0.005,0.001] [--fill shell|solid|both]
//                      [--coverage] [--repeats 20] [--warmup 3]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "base/check.h"
#include "bench/bench_stats.h"
#include "mesh/mesh.h"
#include "octree/build.h"
#include "octree/cuda/octree_build_cuda.h"

namespace {

using oc::bench::median;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool identical(const oc::Octree& a, const oc::Octree& b) {
  const oc::OctreeHeader &h = a.header, &g = b.header;  // field by field: the struct has padding
  return std::memcmp(&h.root_min, &g.root_min, sizeof h.root_min) == 0 &&
         h.root_size == g.root_size && h.resolution == g.resolution && h.depth == g.depth &&
         h.node_count == g.node_count && h.leaf_count == g.leaf_count &&
         a.brick_base == b.brick_base && a.nodes.size() == b.nodes.size() &&
         std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(oc::OctreeNode)) ==
             0 &&
         a.leaf_codes == b.leaf_codes && a.bricks.size() == b.bricks.size() &&
         std::memcmp(a.bricks.data(), b.bricks.data(), a.bricks.size() * sizeof(oc::OctreeBrick)) ==
             0 &&
         a.coverage == b.coverage;
}

int run(int argc, char** argv) {
  std::string model = std::string(OC_ASSET_DIR) + "/dragon_vrip.ply.gz";
  std::vector<double> resolutions = {0.005, 0.002, 0.001};
  std::vector<oc::Fill> fills = {oc::Fill::Shell, oc::Fill::Solid};
  bool coverage = false;
  int repeats = 20, warmup = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw oc::Error(a + " needs a value");
      return argv[++i];
    };
    if (a == "--model") {
      model = value();
    } else if (a == "--res") {
      resolutions.clear();
      std::stringstream s(value());
      for (std::string t; std::getline(s, t, ',');) resolutions.push_back(std::stod(t));
    } else if (a == "--fill") {
      const std::string f = value();
      fills = f == "both" ? std::vector<oc::Fill>{oc::Fill::Shell, oc::Fill::Solid}
                          : std::vector<oc::Fill>{oc::parse_fill(f)};
    } else if (a == "--coverage") {
      coverage = true;
    } else if (a == "--repeats") {
      repeats = std::max(1, std::stoi(value()));
    } else if (a == "--warmup") {
      warmup = std::max(0, std::stoi(value()));
    } else {
      throw oc::Error("unknown argument " + a);
    }
  }
  const oc::Mesh mesh = oc::load_mesh(model);
  oc::CudaOctreeBuilder gpu;
  const auto t_up = std::chrono::steady_clock::now();
  gpu.set_mesh(mesh);
  std::printf("model %s: %zu triangles, %zu vertices; mesh upload %.2f ms\n", model.c_str(),
              mesh.triangles.size(), mesh.positions.size(), seconds_since(t_up) * 1e3);
  std::printf("%-8s %-6s %-4s %10s %10s %12s %12s %12s %13s %12s %9s\n", "res", "fill", "cov",
              "leaves", "nodes", "gpu med ms", "gpu min ms", "rebuild ms", "+estimate ms",
              "cpu med ms", "identical");
  for (double r : resolutions)
    for (oc::Fill f : fills) {
      oc::BuildOptions o;
      o.resolution = r;
      o.fill = f;
      o.coverage = coverage;
      std::vector<double> cpu;
      oc::Octree ref;
      for (int k = 0; k < 3; ++k) {
        ref = oc::build_octree(mesh, o);
        cpu.push_back(ref.build_seconds);
      }
      gpu.build(o);  // the estimate and refusal once, as the caller of a rebuild does
      for (int k = 0; k < warmup; ++k) gpu.build(o, false);
      std::vector<double> device, rebuild;
      for (int k = 0; k < repeats; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        gpu.build(o, false);
        rebuild.push_back(seconds_since(t0));
        device.push_back(gpu.last_build_seconds());
      }
      const auto t1 = std::chrono::steady_clock::now();
      gpu.build(o, true);
      const double with_estimate = seconds_since(t1);
      const oc::Octree got = gpu.download();
      std::printf("%-8g %-6s %-4s %10u %10u %12.3f %12.3f %12.3f %13.3f %12.2f %9s\n", r,
                  oc::fill_name(f), coverage ? "yes" : "no", ref.header.leaf_count,
                  ref.header.node_count, median(device) * 1e3,
                  *std::min_element(device.begin(), device.end()) * 1e3, median(rebuild) * 1e3,
                  with_estimate * 1e3, median(cpu) * 1e3, identical(ref, got) ? "yes" : "NO");
      std::fflush(stdout);
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "oc_gpu_build_bench: %s\n", e.what());
    return 1;
  }
}
