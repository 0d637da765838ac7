// CUDA backend: the shared renderer (render/backend_renderer.h) over device memory, its kernels
// launched on one stream. The octree's node array is uploaded in one copy; accumulation stays on
// the device; the film tone-maps into any device buffer (a mapped GL pixel buffer in the viewer).
#include <cuda_runtime.h>

#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "octree/cuda/cuda_exec.cuh"
#include "render/backend_renderer.h"
#include "render/cuda/cuda_renderer.h"
#include "render/cuda/regenerate.cuh"
#include "render/cuda/wavefront.cuh"
#include "render/pixel_tiles.h"

namespace oc {

namespace {

// Threads per block: measured (BENCHMARKS.md); OC_CUDA_BLOCK overrides for experiments.
int block_size() {
  if (const char* e = std::getenv("OC_CUDA_BLOCK")) {
    const int b = std::atoi(e);
    if (b >= 32 && b <= 1024 && b % 32 == 0) return b;
  }
  return 64;
}

// How a beauty pass runs (docs/method.md, section 4), OC_CUDA_DESIGN: the megakernel (one pixel
// a thread), a wavefront with stream compaction, or persistent threads that regenerate finished
// paths (render/cuda/regenerate.cuh). Unset: regenerating paths for the physical medium, the
// megakernel for the opacity model (each the faster on an H100, BENCHMARKS.md).
enum class PassDesign { Auto, Megakernel, Wavefront, Regenerate };
PassDesign pass_design() {
  const char* e = std::getenv("OC_CUDA_DESIGN");
  const std::string d = e ? e : "";
  if (d == "megakernel") return PassDesign::Megakernel;
  if (d == "wavefront") return PassDesign::Wavefront;
  if (d == "regenerate") return PassDesign::Regenerate;
  return PassDesign::Auto;
}

// The register cap the environment variable `name` gives, if it is one of `caps` (the caps a
// build carries for those kernels), else `fallback`.
template <size_t N>
int env_register_cap(const char* name, const int (&caps)[N], int fallback) {
  if (const char* e = std::getenv(name)) {
    const int r = std::atoi(e);
    for (int c : caps)
      if (r == c) return r;
  }
  return fallback;
}

// The regenerating kernels' register cap, OC_CUDA_REGEN_REGS (one of kRegenRegCaps), else 128:
// the bundled cloud at 1920x1080 on an H100, 156.1 M samples/s at 128 against 150.3 at 96,
// 145.1 at 80 and 140.9 at 64 (the megakernel at its 64: 139.5; BENCHMARKS.md, session 16).
int regen_regs() {
  return env_register_cap("OC_CUDA_REGEN_REGS", kRegenRegCaps, 128);
}

// The register caps for the opacity model's megakernel (its four beauty kernels),
// OC_CUDA_PASS_REGS: 96 and 128 are launches under __maxnreg__; 64, the default, is the plain
// launch under the build's -maxrregcount (OC_CUDA_MAXRREG, 64 unless set) that every other kernel
// has. Figure 8 on an H200: 64 the fastest for both estimators (BENCHMARKS.md, session 17).
constexpr int kPassRegCaps[] = {64, 96, 128};
int pass_regs() {
  return env_register_cap("OC_CUDA_PASS_REGS", kPassRegCaps, 64);
}
template <class K>
struct IsOpacityPass : std::false_type {};
template <>
struct IsOpacityPass<RenderPassKernel<PassKind::OpacityBeauty>> : std::true_type {};
template <>
struct IsOpacityPass<RenderPassKernel<PassKind::OpacityBeautyGrid>> : std::true_type {};
template <>
struct IsOpacityPass<RenderPassKernel<PassKind::OpacityBeautyCached>> : std::true_type {};
template <>
struct IsOpacityPass<RenderPassKernel<PassKind::OpacityBeautyGridCached>> : std::true_type {};

// OC_CUDA_PIXELS=rows: the render kernels take pixels in rows (the order before 8 x 4 tiles).
bool row_pixel_order() {
  const char* e = std::getenv("OC_CUDA_PIXELS");
  return e && std::string(e) == "rows";
}

class CudaEvent {
 public:
  CudaEvent() { CUDA_CHECK(cudaEventCreate(&e_)); }
  CudaEvent(const CudaEvent&) = delete;
  CudaEvent& operator=(const CudaEvent&) = delete;
  ~CudaEvent() { cudaEventDestroy(e_); }
  cudaEvent_t get() const { return e_; }

 private:
  cudaEvent_t e_{};
};

// Sets `device` current and makes the renderer's stream on it.
cudaStream_t renderer_stream(int device) {
  CUDA_CHECK(cudaSetDevice(device));
  cudaStream_t s{};
  CUDA_CHECK(cudaStreamCreate(&s));
  return s;
}

// The renderer's Device (render/backend_renderer.h): the CUDA executor (octree/cuda/cuda_exec.cuh:
// for_each, upload, download, synchronize over DeviceBuffer) with the renderer's verbs.
class CudaDevice : public CudaExec {
 public:
  static constexpr Backend kBackend = Backend::Cuda;
  static constexpr bool kHostMemory = false;
  using CudaExec::download;
  using CudaExec::upload;

  explicit CudaDevice(int device)
      : CudaExec(renderer_stream(device), block_size()), design_(pass_design()) {
    cudaDeviceProp prop{};
    CUDA_CHECK(cudaGetDeviceProperties(&prop, device));
    name_ = prop.name;
  }
  CudaDevice(const CudaDevice&) = delete;
  CudaDevice& operator=(const CudaDevice&) = delete;
  ~CudaDevice() { cudaStreamDestroy(stream_); }

  std::string name() const { return name_; }

  // CUDA events around f's kernels, after which the stream is synchronised.
  template <class F>
  double timed(F&& f) {
    CUDA_CHECK(cudaEventRecord(start_.get(), stream_));
    f();
    CUDA_CHECK(cudaEventRecord(stop_.get(), stream_));
    CUDA_CHECK(cudaEventSynchronize(stop_.get()));
    float ms = 0.0f;
    CUDA_CHECK(cudaEventElapsedTime(&ms, start_.get(), stop_.get()));
    return double(ms) * 1e-3;
  }

  // Pixels in 8 x 4 tiles a warp (render/pixel_tiles.h); OC_CUDA_PIXELS=rows keeps row order
  // (for comparison: BENCHMARKS.md).
  // The opacity model's beauty kernels run under the pass register cap (pass_regs).
  template <class K>
  void for_each_pixel(uint32_t w, uint32_t h, const K& k, const char* what) {
    if constexpr (IsOpacityPass<K>::value) {
      if (pass_regs_ == 96) return pixels_capped<96>(w, h, k, what);
      if (pass_regs_ == 128) return pixels_capped<128>(w, h, k, what);
    }
    if (rows_)
      for_each(w * h, k, what);
    else
      for_each(uint32_t(tiled_launch_size(w, h)), TiledPixels<K>{k, w, h}, what);
  }

  // for_each_pixel under the register cap Regs.
  template <int Regs, class K>
  void pixels_capped(uint32_t w, uint32_t h, const K& k, const char* what) {
    if (rows_)
      cuda_parallel_for_capped<Regs>(w * h, k, block_, stream_, what);
    else
      cuda_parallel_for_capped<Regs>(uint32_t(tiled_launch_size(w, h)), TiledPixels<K>{k, w, h},
                                     block_, stream_, what);
  }

  // The device's free and total memory (cudaMemGetInfo), bytes.
  bool memory(uint64_t& free_bytes, uint64_t& total_bytes) const {
    size_t f = 0, t = 0;
    CUDA_CHECK(cudaMemGetInfo(&f, &t));
    free_bytes = f;
    total_bytes = t;
    return true;
  }
  // Throws oc::Error before an allocation of `bytes` that the device's free memory cannot hold.
  void check_room(uint64_t bytes, const char* what) const {
    uint64_t f = 0, t = 0;
    memory(f, t);
    if (bytes > f)
      throw Error(std::string("out of GPU memory: ") + what + " needs " +
                  std::to_string((bytes + 1048575) / 1048576) + " MiB, " + name_ + " has " +
                  std::to_string(f / 1048576) + " MiB free of " + std::to_string(t / 1048576));
  }

  // From device memory (another owner's array) into b, on the device.
  template <class T>
  void copy_within(Buffer<T>& b, const T* device, size_t count, const char* what) {
    synchronize();
    b.resize(count, what);
    if (count)
      CUDA_CHECK(
          cudaMemcpyAsync(b.get(), device, count * sizeof(T), cudaMemcpyDeviceToDevice, stream_));
  }
  template <class T>
  void fill_zero(Buffer<T>& b) {
    if (b.size()) CUDA_CHECK(cudaMemsetAsync(b.get(), 0, b.size() * sizeof(T), stream_));
  }

  // Regenerating paths (the physical medium's default, or OC_CUDA_DESIGN=regenerate) and the
  // wavefront design variant (OC_CUDA_DESIGN=wavefront) render beauty passes their own way; the
  // megakernel loops a pass's samples inside each thread (the common path of
  // backend_renderer.h). Sessions 6-11 launched one sample per pixel per launch instead, after
  // looped samples were measured to differ from fresh threads in 1 sample of 120; on the H100
  // (2026-12-22) GpuRender.LoopedSamplesEqualFreshThreads finds 0 differences in all six
  // code-generation variants, so that fork is gone.
  bool custom_pass(const RenderParams& p, const FilmView& film, uint32_t first, uint32_t spp) {
    if (p.aov != Aov::Beauty) return false;
    if (design_ == PassDesign::Wavefront) {
      wave_.render(p, film, first, spp, block_, stream_);
      return true;
    }
    const bool regen = design_ == PassDesign::Regenerate ||
                       (design_ == PassDesign::Auto && p.scene.model == CloudModel::Physical);
    if (!regen) return false;
    regen_.render(p, film, first, spp, block_, regen_regs_, stream_);
    return true;
  }

 private:
  PassDesign design_;
  int regen_regs_ = regen_regs();
  int pass_regs_ = pass_regs();
  RegeneratingPaths regen_;
  bool rows_ = row_pixel_order();
  std::string name_;
  CudaEvent start_, stop_;
  Wavefront wave_;
};

class CudaFilm final : public BackendFilm<CudaDevice, DeviceFilm> {
 public:
  using BackendFilm::BackendFilm;
  using BackendFilm::tonemap;
  void tonemap(DevicePixels out, const ToneMap& tone) override { tonemap_into(out.rgba, tone); }
};

}  // namespace

std::unique_ptr<Renderer> make_cuda_renderer() {
  int count = 0;
  const cudaError_t e = cudaGetDeviceCount(&count);
  if (e != cudaSuccess) {
    (void)cudaGetLastError();
    throw Error(std::string("no usable CUDA device: ") + cudaGetErrorString(e));
  }
  if (count == 0) throw Error("no CUDA device found");
  // The first device that can run sm_90 code or JIT the PTX (any compute capability >= 9.0).
  for (int d = 0; d < count; ++d) {
    cudaDeviceProp prop{};
    if (cudaGetDeviceProperties(&prop, d) != cudaSuccess) continue;
    if (prop.major >= 9) return std::make_unique<BackendRenderer<CudaDevice, CudaFilm>>(d);
  }
  throw Error(
      "no CUDA device of compute capability 9.0 or newer (this build targets sm_90 and compute_90 "
      "PTX)");
}

}  // namespace oc
