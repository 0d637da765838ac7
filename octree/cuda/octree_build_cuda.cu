// The octree pipeline (octree/build_pipeline.h) on the CUDA executor (octree/cuda/cuda_exec.cuh):
// one stream, its buffers from the stream-ordered allocator. Built with --fmad=false
// (CMakeLists.txt), so the kernels round as the host builder does.
#include <cuda_runtime.h>

#include <algorithm>
#include <string>
#include <utility>

#include "octree/build_pipeline.h"
#include "octree/cuda/cuda_exec.cuh"
#include "octree/cuda/octree_build_cuda.h"

namespace oc {

namespace {

int usable_device() {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess) {
    (void)cudaGetLastError();
    throw Error(std::string("no usable CUDA device: ") + cudaGetErrorString(e));
  }
  for (int d = 0; d < count; ++d) {
    cudaDeviceProp prop{};
    if (cudaGetDeviceProperties(&prop, d) == cudaSuccess && prop.major >= 9) return d;
  }
  throw Error("no CUDA device of compute capability 9.0 or newer for the octree build");
}

}  // namespace

struct CudaOctreeBuilder::Impl {
  cudaStream_t stream{};
  cudaEvent_t start{}, stop{};
  std::unique_ptr<CudaExec> ex;
  PipelineMesh<CudaExec> mesh;
  Mesh host_mesh;  // the estimate's input (host work, before anything is allocated)
  bool have_mesh = false;
  PipelineOctree<CudaExec> tree;
  DeviceOctreeArrays arrays;
  double seconds = 0.0;
};

CudaOctreeBuilder::CudaOctreeBuilder() : impl_(std::make_unique<Impl>()) {
  const int device = usable_device();
  CUDA_CHECK(cudaSetDevice(device));
  CUDA_CHECK(cudaStreamCreate(&impl_->stream));
  // The pool keeps up to 1 GiB of freed memory for the next rebuild; more goes back at the
  // synchronisations.
  cudaMemPool_t pool{};
  CUDA_CHECK(cudaDeviceGetDefaultMemPool(&pool, device));
  uint64_t keep = uint64_t(1) << 30;
  CUDA_CHECK(cudaMemPoolSetAttribute(pool, cudaMemPoolAttrReleaseThreshold, &keep));
  CUDA_CHECK(cudaEventCreate(&impl_->start));
  CUDA_CHECK(cudaEventCreate(&impl_->stop));
  impl_->ex = std::make_unique<CudaExec>(impl_->stream, 256);
}

CudaOctreeBuilder::~CudaOctreeBuilder() {
  if (!impl_) return;
  impl_->tree = PipelineOctree<CudaExec>();
  impl_->ex.reset();
  cudaEventDestroy(impl_->start);
  cudaEventDestroy(impl_->stop);
  cudaStreamDestroy(impl_->stream);
}

void CudaOctreeBuilder::set_mesh(const Mesh& mesh) {
  const StreamOrderedAllocation on_stream(impl_->stream);
  impl_->have_mesh = false;
  impl_->mesh.upload(*impl_->ex, mesh);
  impl_->host_mesh = mesh;
  impl_->have_mesh = true;
}

const DeviceOctreeArrays& CudaOctreeBuilder::build(const BuildOptions& options, bool estimate_first,
                                                   bool* over_budget) {
  if (over_budget) *over_budget = false;
  if (!impl_->have_mesh) throw Error("the GPU octree build has no mesh");
  Impl& m = *impl_;
  const StreamOrderedAllocation on_stream(m.stream);
  m.arrays = DeviceOctreeArrays();
  m.tree = PipelineOctree<CudaExec>();  // the previous result's memory back first
  if (estimate_first) check_octree_budget(normalize_mesh(m.host_mesh), options);
  // GPU memory included: the steps' budget is also what the device has free.
  BuildOptions opt = options;
  size_t free_bytes = 0, total_bytes = 0;
  CUDA_CHECK(cudaMemGetInfo(&free_bytes, &total_bytes));
  // The pool's freed memory kept for reuse counts as free.
  cudaMemPool_t pool{};
  int device = 0;
  CUDA_CHECK(cudaGetDevice(&device));
  CUDA_CHECK(cudaDeviceGetDefaultMemPool(&pool, device));
  uint64_t reserved = 0, used = 0;
  CUDA_CHECK(cudaMemPoolGetAttribute(pool, cudaMemPoolAttrReservedMemCurrent, &reserved));
  CUDA_CHECK(cudaMemPoolGetAttribute(pool, cudaMemPoolAttrUsedMemCurrent, &used));
  const double free_mb = double(free_bytes + (reserved - std::min(reserved, used))) / 1048576.0;
  if (free_mb < opt.max_octree_mb) {
    opt.max_octree_mb = free_mb;
    opt.budget_note = "the GPU's free memory, " + std::to_string(int64_t(free_mb)) + " MiB";
  }
  CUDA_CHECK(cudaEventRecord(m.start, m.stream));
  try {
    m.tree = build_octree_pipeline(*m.ex, m.mesh, m.host_mesh, opt, false);
  } catch (const BuildBudgetError& e) {
    m.ex->release_scratch();
    if (over_budget) *over_budget = true;
    throw Error(e.what());
  } catch (...) {
    m.ex->release_scratch();
    throw;
  }
  m.ex->release_scratch();
  CUDA_CHECK(cudaEventRecord(m.stop, m.stream));
  CUDA_CHECK(cudaEventSynchronize(m.stop));
  float ms = 0.0f;
  CUDA_CHECK(cudaEventElapsedTime(&ms, m.start, m.stop));
  m.seconds = double(ms) * 1e-3;
  DeviceOctreeArrays& a = m.arrays;
  a.header = m.tree.header;
  a.fill = m.tree.fill;
  a.brick_base = m.tree.brick_base;
  a.brick_count = m.tree.brick_count;
  a.file_center = m.tree.file_center;
  a.scale = m.tree.scale;
  a.nodes = m.tree.nodes.get();
  a.bricks = m.tree.bricks.get();
  a.upper64 = m.tree.upper64.get();
  a.upper64_count = m.tree.upper64_count;
  a.leaf_codes = m.tree.leaf_codes.get();
  a.coverage = m.tree.has_coverage ? m.tree.coverage.get() : nullptr;
  a.peak_bytes = m.tree.peak_bytes;
  return a;
}

const DeviceOctreeArrays& CudaOctreeBuilder::result() const {
  return impl_->arrays;
}

double CudaOctreeBuilder::last_build_seconds() const {
  return impl_->seconds;
}

Octree CudaOctreeBuilder::download() const {
  Octree o = download_octree(*impl_->ex, impl_->tree);
  o.build_seconds = impl_->seconds;
  return o;
}

std::shared_ptr<const OctreeArrays> CudaOctreeBuilder::take_result() {
  struct Holder {
    PipelineOctree<CudaExec> tree;
    OctreeArrays arrays;
  };
  auto h = std::make_shared<Holder>();
  h->tree = std::move(impl_->tree);
  h->arrays = impl_->arrays;
  impl_->arrays = OctreeArrays();
  return std::shared_ptr<const OctreeArrays>(h, &h->arrays);
}

bool cuda_build_available() {
  try {
    usable_device();
    return true;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace oc
