// The octree built where the renderer is (app/backend_octree.h).
#include "app/backend_octree.h"

#include <cstdlib>
#include <sstream>

#include "base/check.h"

#if defined(OC_HAVE_CUDA)
#include "octree/cuda/octree_build_cuda.h"
#endif

namespace oc {

namespace {

// Where the octree is built with the CUDA renderer: on the GPU by default since its proof on an
// H100 (2026-12-22: the GpuBuild suite, the build benchmark's octrees identical to the CPU
// builder's on the dragon at every resolution, compute-sanitizer memcheck and racecheck clean;
// BENCHMARKS.md). OC_OCTREE_BUILD=cpu asks for the CPU builder (the reference), and
// OC_OCTREE_BUILD=gpu for the GPU build explicitly. The default is set here and nowhere else.
constexpr bool kGpuBuildByDefault = true;

bool cpu_build_asked() {
  const char* v = std::getenv("OC_OCTREE_BUILD");
  if (v && std::string(v) == "gpu") return false;
  if (v && std::string(v) == "cpu") return true;
  return !kGpuBuildByDefault;
}

}  // namespace

struct OctreeBuildSession::Impl {
#if defined(OC_HAVE_CUDA)
  std::unique_ptr<CudaOctreeBuilder> gpu;
  std::shared_ptr<const Mesh> mesh;  // the mesh on the device (kept so its address stays unique)
  bool gpu_failed = false;           // no usable device: not tried again
#endif
};

OctreeBuildSession::OctreeBuildSession() : impl_(std::make_unique<Impl>()) {}
OctreeBuildSession::~OctreeBuildSession() = default;

Octree OctreeBuildSession::build(const std::shared_ptr<const Mesh>& mesh, const BuildOptions& opt,
                                 const BuildPlace& place, std::string* note) {
  OC_CHECK(mesh != nullptr);
  // A volume model is built on the CPU (octree/build_grid.h); the GPU builder voxelises meshes.
  if (mesh->grid) {
    if (note) *note = "built on the CPU (a volume model: its voxels are the leaves)";
    return build_octree(*mesh, opt);
  }
  const bool on_gpu = place.gpu && !cpu_build_asked();
#if defined(OC_HAVE_CUDA)
  Impl& m = *impl_;
  if (on_gpu && !m.gpu_failed) {
    validate_mesh(*mesh);
    if (place.estimate_first) check_octree_budget(normalize_mesh(*mesh), opt);
    bool over_budget = false;
    try {
      if (!m.gpu) m.gpu = std::make_unique<CudaOctreeBuilder>();
      if (m.mesh != mesh) {
        m.mesh.reset();
        m.gpu->set_mesh(*mesh);
        m.mesh = mesh;
      }
      const OctreeArrays& a = m.gpu->build(opt, false, &over_budget);
      Octree tree;
      if (place.host_copy) {
        tree = m.gpu->download();
      } else {  // the header and counts only; the arrays stay on the device
        tree.header = a.header;
        tree.fill = a.fill;
        tree.brick_base = a.brick_base;
        tree.file_center = a.file_center;
        tree.scale = a.scale;
      }
      tree.build_seconds = m.gpu->last_build_seconds();
      std::ostringstream s;
      s.precision(1);
      s << std::fixed << "built on the GPU (" << double(a.peak_bytes) / 1048576.0
        << " MiB peak device memory)";
      tree.device = m.gpu->take_result();
      if (note) *note = s.str();
      return tree;
    } catch (const Error& e) {
      if (opt.cancel && opt.cancel->load()) throw;  // a cancel is not a failure
      if (over_budget) {
        check_octree_budget(normalize_mesh(*mesh), opt);  // the CPU builder's message
        throw;
      }
      if (!m.gpu) m.gpu_failed = true;
      if (note) *note = std::string("built on the CPU: the GPU build failed (") + e.what() + ")";
      return build_octree(*mesh, opt);
    }
  }
#endif
  if (note)
    *note =
        place.gpu && !on_gpu  // asked for, but OC_OCTREE_BUILD (or the default) says the CPU
            ? (kGpuBuildByDefault ? "built on the CPU (OC_OCTREE_BUILD=cpu)"
                                  : "built on the CPU (OC_OCTREE_BUILD=gpu builds it on the GPU)")
            : "built on the CPU";
  return build_octree(*mesh, opt);
}

Octree build_octree_for(const Renderer& renderer, const Mesh& mesh, const BuildOptions& opt,
                        bool host_arrays, std::string* note) {
  BuildPlace place;
  place.gpu = renderer.backend() == Backend::Cuda && !host_arrays;
  place.host_copy = false;
  place.estimate_first = true;  // the estimate is reported, and a refusal allocates nothing
  OctreeBuildSession session;
  // The caller's mesh, not owned: the session only needs it for this build.
  const std::shared_ptr<const Mesh> borrowed(&mesh, [](const Mesh*) {});
  Octree tree = session.build(borrowed, opt, place, note);
  if (note && renderer.backend() == Backend::Cuda && host_arrays)
    *note = "built on the CPU (a split render hashes it in host memory)";
  return tree;
}

size_t octree_node_bytes(const Octree& tree) {
  return size_t(tree.header.node_count) * sizeof(OctreeNode);
}

size_t octree_coverage_bytes(const Octree& tree) {
  if (tree.device && tree.nodes.empty())
    return tree.device->coverage ? size_t(tree.header.leaf_count) : 0;
  return tree.coverage_bytes();
}

}  // namespace oc
