// The CUDA executor of the octree pipeline (octree/build_pipeline.h): the kernels launched on one
// stream, CUB's radix sort and exclusive scan, device buffers that name what did not fit.
// Built with --fmad=false (CMakeLists.txt), so the kernels round as the host builder does.
#include <cuda_runtime.h>

#include <algorithm>
#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_scan.cuh>
#include <string>
#include <utility>

#include "octree/build_pipeline.h"
#include "render/cuda/cuda_check.h"
#include "render/cuda/device_buffer.h"
#include "render/cuda/launch.cuh"
#include "render/cuda/octree_build_cuda.h"

namespace oc {

namespace {

template <class Out>
struct AddAs {
  __host__ __device__ Out operator()(Out a, Out b) const { return a + b; }
};

// The stream of the build running on this thread (CudaOctreeBuilder sets it).
cudaStream_t& build_stream() {
  thread_local cudaStream_t s = nullptr;
  return s;
}

// Device memory from the stream-ordered allocator (cudaMallocAsync on the build's stream): a
// rebuild reuses the pool's memory instead of cudaMalloc and a synchronising cudaFree for each
// of its few dozen buffers. Freed on the legacy default stream, which waits for the build's
// stream, so a buffer handed to another owner (take_result) may outlive the builder.
template <class T>
class StreamBuffer {
 public:
  StreamBuffer() = default;
  StreamBuffer(const StreamBuffer&) = delete;
  StreamBuffer& operator=(const StreamBuffer&) = delete;
  ~StreamBuffer() { release(); }
  void resize(size_t count, const char* what) {
    if (count <= capacity_) {
      size_ = count;
      return;
    }
    release();
    if (count == 0) return;
    const cudaError_t e =
        cudaMallocAsync(reinterpret_cast<void**>(&ptr_), count * sizeof(T), stream());
    if (e != cudaSuccess) {
      (void)cudaGetLastError();
      ptr_ = nullptr;
      throw Error(std::string("out of GPU memory: ") + what + " needs " +
                  std::to_string((count * sizeof(T) + 1048575) / 1048576) + " MiB (" +
                  cudaGetErrorString(e) + ")");
    }
    size_ = capacity_ = count;
  }
  void upload(const T* host, size_t count, const char* what) {
    resize(count, what);
    if (count)
      CUDA_CHECK(cudaMemcpyAsync(ptr_, host, count * sizeof(T), cudaMemcpyHostToDevice, stream()));
    CUDA_CHECK(cudaStreamSynchronize(stream()));  // `host` may go away after the call
  }
  void release() {
    if (ptr_) cudaFreeAsync(ptr_, cudaStreamLegacy);
    ptr_ = nullptr;
    size_ = capacity_ = 0;
  }
  void swap(StreamBuffer& o) noexcept {
    std::swap(ptr_, o.ptr_);
    std::swap(size_, o.size_);
    std::swap(capacity_, o.capacity_);
  }
  T* get() const { return ptr_; }
  size_t size() const { return size_; }

 private:
  static cudaStream_t& stream() { return build_stream(); }
  T* ptr_ = nullptr;
  size_t size_ = 0, capacity_ = 0;
};

class CudaBuildExec {
 public:
  template <class T>
  using Buffer = StreamBuffer<T>;

  explicit CudaBuildExec(cudaStream_t stream) : stream_(stream) {}

  template <class Kernel>
  void for_each(uint32_t n, const Kernel& k, const char* what) {
    cuda_parallel_for(n, k, 256, stream_, what);
  }

  template <class In, class Out>
  uint64_t exclusive_scan(const In* in, Out* out, uint32_t n) {
    if (n == 0) return 0;
    size_t bytes = 0;
    CUDA_CHECK(
        cub::DeviceScan::ExclusiveScan(nullptr, bytes, in, out, AddAs<Out>{}, Out(0), n, stream_));
    temp_.resize(bytes, "the scan's scratch");
    CUDA_CHECK(cub::DeviceScan::ExclusiveScan(temp_.get(), bytes, in, out, AddAs<Out>{}, Out(0), n,
                                              stream_));
    Out last_out = 0;
    In last_in = 0;
    CUDA_CHECK(
        cudaMemcpyAsync(&last_out, out + (n - 1), sizeof(Out), cudaMemcpyDeviceToHost, stream_));
    CUDA_CHECK(
        cudaMemcpyAsync(&last_in, in + (n - 1), sizeof(In), cudaMemcpyDeviceToHost, stream_));
    CUDA_CHECK(cudaStreamSynchronize(stream_));
    return uint64_t(last_out) + uint64_t(last_in);
  }

  void sort_keys(Buffer<uint64_t>& keys, uint32_t n, int end_bit) {
    if (n < 2) return;
    alt_keys_.resize(n, "the sort's second key buffer");
    cub::DoubleBuffer<uint64_t> k(keys.get(), alt_keys_.get());
    size_t bytes = 0;
    CUDA_CHECK(cub::DeviceRadixSort::SortKeys(nullptr, bytes, k, n, 0, end_bit, stream_));
    temp_.resize(bytes, "the sort's scratch");
    CUDA_CHECK(cub::DeviceRadixSort::SortKeys(temp_.get(), bytes, k, n, 0, end_bit, stream_));
    if (k.Current() != keys.get())
      CUDA_CHECK(cudaMemcpyAsync(keys.get(), k.Current(), size_t(n) * 8, cudaMemcpyDeviceToDevice,
                                 stream_));
  }

  void sort_pairs(Buffer<uint64_t>& keys, Buffer<uint64_t>& values, uint32_t n, int end_bit) {
    if (n < 2) return;
    alt_keys_.resize(n, "the sort's second key buffer");
    alt_values_.resize(n, "the sort's second value buffer");
    cub::DoubleBuffer<uint64_t> k(keys.get(), alt_keys_.get());
    cub::DoubleBuffer<uint64_t> v(values.get(), alt_values_.get());
    size_t bytes = 0;
    CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, bytes, k, v, n, 0, end_bit, stream_));
    temp_.resize(bytes, "the sort's scratch");
    CUDA_CHECK(cub::DeviceRadixSort::SortPairs(temp_.get(), bytes, k, v, n, 0, end_bit, stream_));
    if (k.Current() != keys.get())
      CUDA_CHECK(cudaMemcpyAsync(keys.get(), k.Current(), size_t(n) * 8, cudaMemcpyDeviceToDevice,
                                 stream_));
    if (v.Current() != values.get())
      CUDA_CHECK(cudaMemcpyAsync(values.get(), v.Current(), size_t(n) * 8, cudaMemcpyDeviceToDevice,
                                 stream_));
  }

  // The second buffers and CUB's scratch (queried from CUB for this n).
  uint64_t sort_scratch_bytes(uint32_t n, bool pairs) {
    if (n < 2) return 0;
    size_t bytes = 0;
    cub::DoubleBuffer<uint64_t> k(nullptr, nullptr), v(nullptr, nullptr);
    if (pairs)
      CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, bytes, k, v, n, 0, 64, stream_));
    else
      CUDA_CHECK(cub::DeviceRadixSort::SortKeys(nullptr, bytes, k, n, 0, 64, stream_));
    return uint64_t(n) * (pairs ? 16u : 8u) + bytes;
  }

  template <class T>
  void upload(Buffer<T>& b, const T* host, size_t count, const char* what) {
    CUDA_CHECK(cudaStreamSynchronize(stream_));
    b.upload(host, count, what);
  }
  template <class T>
  void download(const Buffer<T>& b, T* host, size_t count) {
    if (count)
      CUDA_CHECK(
          cudaMemcpyAsync(host, b.get(), count * sizeof(T), cudaMemcpyDeviceToHost, stream_));
    CUDA_CHECK(cudaStreamSynchronize(stream_));
  }

  // The scratch kept between builds (released after each, so the budget sees all of it).
  void release_scratch() {
    alt_keys_.release();
    alt_values_.release();
    temp_.release();
  }

 private:
  cudaStream_t stream_;
  StreamBuffer<uint64_t> alt_keys_, alt_values_;
  StreamBuffer<uint8_t> temp_;
};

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
  std::unique_ptr<CudaBuildExec> ex;
  PipelineMesh<CudaBuildExec> mesh;
  Mesh host_mesh;  // the estimate's input (host work, before anything is allocated)
  bool have_mesh = false;
  PipelineOctree<CudaBuildExec> tree;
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
  impl_->ex = std::make_unique<CudaBuildExec>(impl_->stream);
}

CudaOctreeBuilder::~CudaOctreeBuilder() {
  if (!impl_) return;
  impl_->tree = PipelineOctree<CudaBuildExec>();
  impl_->ex.reset();
  cudaEventDestroy(impl_->start);
  cudaEventDestroy(impl_->stop);
  cudaStreamDestroy(impl_->stream);
}

void CudaOctreeBuilder::set_mesh(const Mesh& mesh) {
  build_stream() = impl_->stream;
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
  build_stream() = m.stream;
  m.arrays = DeviceOctreeArrays();
  m.tree = PipelineOctree<CudaBuildExec>();  // the previous result's memory back first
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
    PipelineOctree<CudaBuildExec> tree;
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
