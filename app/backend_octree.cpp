// The octree built where the renderer is (app/backend_octree.h).
#include "app/backend_octree.h"

#include <cstdlib>
#include <sstream>

#include "base/check.h"

#if defined(OC_HAVE_CUDA)
#include "render/cuda/octree_build_cuda.h"
#endif

namespace oc {

void BackendOctree::install(Renderer& renderer) const {
  if (!on_device) {
    renderer.set_octree(tree);
    return;
  }
  if (!renderer.set_resident_octree(arrays))
    throw Error("the renderer cannot take an octree in device memory");
}

namespace {

// Where the octree is built with the CUDA renderer. The GPU build has not yet run on a GPU (no
// device machine could be had in the sessions since it was written): until its GPU tests pass
// there, the CPU builder (the reference) stays the default and OC_OCTREE_BUILD=gpu asks for the
// GPU build; OC_OCTREE_BUILD=cpu is the CPU builder explicitly. Once proven, the default flips
// here (kGpuBuildByDefault) and nowhere else.
constexpr bool kGpuBuildByDefault = false;

bool cpu_build_asked() {
  const char* v = std::getenv("OC_OCTREE_BUILD");
  if (v && std::string(v) == "gpu") return false;
  if (v && std::string(v) == "cpu") return true;
  return !kGpuBuildByDefault;
}

}  // namespace

BackendOctree build_octree_for(const Renderer& renderer, const Mesh& mesh, const BuildOptions& opt,
                               bool host_arrays) {
  BackendOctree out;
  const bool cpu_forced = cpu_build_asked() || host_arrays;
#if defined(OC_HAVE_CUDA)
  if (renderer.backend() == Backend::Cuda && !cpu_forced) {
    validate_mesh(mesh);
    check_octree_budget(normalize_mesh(mesh), opt);  // the CPU builder's refusal, unchanged
    try {
      auto builder = std::make_shared<CudaOctreeBuilder>();
      builder->set_mesh(mesh);
      const OctreeArrays& a = builder->build(opt, false);
      out.on_device = true;
      out.arrays = a;
      out.owner = builder;
      out.tree.header = a.header;
      out.tree.fill = a.fill;
      out.tree.brick_base = a.brick_base;
      out.tree.file_center = a.file_center;
      out.tree.scale = a.scale;
      out.tree.build_seconds = builder->last_build_seconds();
      std::ostringstream s;
      s.precision(1);
      s << std::fixed << "octree built on the GPU (" << double(a.peak_bytes) / 1048576.0
        << " MiB peak device memory)";
      out.note = s.str();
      return out;
    } catch (const Error& e) {
      out.note = std::string("octree built on the CPU: the GPU build failed (") + e.what() + ")";
    }
  }
#endif
  if (out.note.empty())
    out.note =
        renderer.backend() == Backend::Cuda && cpu_forced
            ? (host_arrays ? "octree built on the CPU (a split render hashes it in host memory)"
               : kGpuBuildByDefault
                   ? "octree built on the CPU (OC_OCTREE_BUILD=cpu)"
                   : "octree built on the CPU (OC_OCTREE_BUILD=gpu builds it on the GPU)")
            : "octree built on the CPU";
  out.tree = build_octree(mesh, opt);
  return out;
}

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
                                 bool on_gpu, std::string* note) {
  OC_CHECK(mesh != nullptr);
  if (cpu_build_asked()) on_gpu = false;
#if defined(OC_HAVE_CUDA)
  Impl& m = *impl_;
  if (on_gpu && !m.gpu_failed) {
    validate_mesh(*mesh);
    // No estimate first (host work over the mesh, most of a rebuild's time): the steps charge
    // their memory before allocating; a refusal gives the CPU builder's message where its
    // estimate refuses too.
    bool over_budget = false;
    try {
      if (!m.gpu) m.gpu = std::make_unique<CudaOctreeBuilder>();
      if (m.mesh != mesh) {
        m.mesh.reset();
        m.gpu->set_mesh(*mesh);
        m.mesh = mesh;
      }
      m.gpu->build(opt, false, &over_budget);
      Octree tree = m.gpu->download();  // the wireframe, stats and exports read the host copy
      tree.device = m.gpu->take_result();
      if (note) *note = "built on the GPU";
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
  (void)on_gpu;  // without CUDA every build is the CPU builder's
  if (note) *note = "built on the CPU";
  return build_octree(*mesh, opt);
}

}  // namespace oc
