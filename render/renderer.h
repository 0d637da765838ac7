// The renderer behind one host-side interface, with a CPU and a CUDA implementation of the same
// kernels (render/kernels.h), both written once in render/backend_renderer.h. Host code only;
// virtual dispatch stays on the host.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/enum_names.h"
#include "octree/octree.h"
#include "render/camera.h"
#include "render/film.h"
#include "render/light_cache_method.h"
#include "render/scene.h"

namespace oc {

enum class Backend { Cpu, Cuda, Auto };
constexpr EnumName<Backend> kBackendNames[] = {
    {Backend::Cpu, "cpu"}, {Backend::Cuda, "cuda"}, {Backend::Auto, "auto"}};
Backend parse_backend(const std::string& s);  // cpu | cuda | auto
const char* backend_name(Backend b);

struct FrameSettings {
  int width = 640, height = 480;  // the whole image, pixels
  uint32_t seed = 1;
  bool jitter = true;
  Aov aov = Aov::Beauty;
  // A band of whole rows of the image (`render --tile`): rows [row_begin, row_begin + rows), rows
  // 0 meaning through the last row. The film holds only the band; every pixel keeps its index in
  // the whole image (camera ray, random numbers), so its value does not depend on the band.
  int row_begin = 0, rows = 0;
  // The progressive sequence's index of the film's first sample (`render --spp-range A:B`: A).
  uint32_t first_sample = 0;
  int band_rows() const { return rows > 0 ? rows : height - row_begin; }
};
// Exact equality of every field (render/renderer.cpp, guarded against a field added unseen).
bool operator==(const FrameSettings& a, const FrameSettings& b);
inline bool operator!=(const FrameSettings& a, const FrameSettings& b) {
  return !(a == b);
}

struct RenderStats {
  uint32_t samples = 0;              // samples per pixel in the film
  double light_cache_seconds = 0.0;  // the last light-cache build (0 when none was built)
  double last_pass_seconds =
      0.0;  // the last render_pass (CUDA events on the GPU, steady clock on the CPU)
  uint32_t light_cache_builds = 0;  // light caches built since the renderer was made
};

// What a render of `tree` at `frame` keeps in the backend's own buffers (device memory on CUDA,
// host memory on the CPU), bytes, before it is allocated: the octree's upload (the nodes above
// the bricks, the bricks, the leaf codes, the coverage), the film (4 doubles a pixel of the
// band) and its tone-map staging (4 bytes a pixel), and the (stratified) light cache, a float a
// leaf, when the scene reads it.
struct BackendMemory {
  uint64_t octree = 0, film = 0, light_cache = 0;
  uint64_t total() const { return octree + film + light_cache; }
};
BackendMemory backend_memory(const Octree& tree, const Scene& scene, const FrameSettings& frame);
struct LightCacheReport;  // render/light_cache_build.h
struct RenderParams;      // render/integrator.h (the path tracer, not needed to drive a renderer)

class Renderer {
 public:
  virtual ~Renderer() = default;
  virtual Backend backend() const = 0;
  virtual std::string device_name() const = 0;
  // Uploads the octree (one copy of the node array). Resets accumulation and the light cache.
  virtual void set_octree(const Octree& tree) = 0;
  // The same from an octree already in this backend's memory (the GPU build's result): copied
  // within that memory, no round trip through the host. Returns false, changing nothing, when
  // the arrays are not in this backend's kind of memory (the CPU backend takes host Octrees).
  virtual bool set_resident_octree(const OctreeArrays& tree) = 0;
  // Applies scene, camera and frame settings. Inputs equal to the last ones change nothing (the
  // samples stay); any difference resets accumulation, and the light cache when its inputs
  // changed (same_light_cache). Returns whether it reset.
  virtual bool set_frame(const Scene& scene, const Camera& camera, const FrameSettings& frame) = 0;
  // Drops the accumulated samples, keeping octree, frame and light cache (benchmarks).
  virtual void reset() = 0;
  // Adds `spp` samples per pixel. Blocks until done.
  virtual void render_pass(uint32_t spp) = 0;
  // A flag another thread sets to stop a running pass (the viewer: a change or Esc takes effect
  // at once, however long the pass). The CPU backend checks it between chunks of at most 256
  // pixels; a stopped pass adds nothing and the accumulation restarts at 0 spp (the caller changes
  // the frame next). The CUDA backend ignores it (its passes are short kernels). Null: none.
  virtual void set_cancel_flag(const std::atomic<bool>* flag) { (void)flag; }
  // The accumulation: means, dropped samples, tone mapping into host memory.
  virtual Film& film() = 0;
  // The same film when it lives in device memory and can tone-map into it; null on the CPU.
  virtual DeviceFilm* device_film() = 0;
  virtual RenderStats stats() const = 0;
  // A backend with memory of its own (a GPU): its free and total bytes now, true. The CPU
  // backend: false (its buffers are host memory, within --max-memory-mb).
  virtual bool device_memory(uint64_t& free_bytes, uint64_t& total_bytes) const = 0;
  // Benchmark: traverses every pixel's primary ray (no jitter) `repeats` times, counting loop
  // steps; returns seconds (CUDA events on the GPU) and the total steps.
  virtual double time_primary_traversal(uint32_t repeats, uint64_t& steps) = 0;

  // The light cache built elsewhere (the viewer's builder thread, render/light_cache_host.h):
  // when deferred, render_pass never builds it, and renders with shadow rays (the same
  // expectation) while the frame's cache is missing. light_cache_wanted: the frame reads a cache
  // that is not there. set_light_cache installs one (host memory, a float per leaf) computed for
  // for_scene and resets accumulation; false (and nothing changes) when it no longer fits the
  // octree or the frame's scene.
  virtual void set_light_cache_deferred(bool deferred) = 0;
  virtual bool light_cache_wanted() const = 0;
  virtual bool set_light_cache(const std::vector<float>& cache, const Scene& for_scene,
                               const LightCacheReport& report, double seconds) = 0;

  // How the renderer's own cache builds are made (the stratified cache unless a benchmark or
  // test asks for the exact reference); a change invalidates the cache.
  virtual void set_light_cache_method(LightCacheMethod method) = 0;
  // Builds the frame's light cache now if it reads one and it is missing (as the next pass would;
  // not when deferred). Benchmarks time it through stats().light_cache_seconds.
  virtual void prepare_light_cache() = 0;
  // The light cache in host memory, a float per leaf (units 1 / world length^2); empty when none
  // is valid.
  virtual void read_light_cache(std::vector<float>& out) = 0;

  uint32_t samples_done() const { return stats().samples; }
};

std::unique_ptr<Renderer> make_cpu_renderer();
// The CUDA backend: render/cuda/cuda_renderer.h. Choosing a backend: app/renderer_factory.h.

// Builds the RenderParams both backends pass to their kernels. coverage: per leaf, in the
// backend's memory, or null (the octree was built without it).
RenderParams make_render_params(const OctreeView& tree, const float* light_cache,
                                const uint8_t* coverage, const float* density, const Scene& scene,
                                const Camera& camera, const FrameSettings& frame,
                                const float* density_corners = nullptr);

// Whether a scene's beauty render reads the per-leaf light cache: the opacity model with the
// cache estimator.
inline bool reads_light_cache(const Scene& s) {
  return s.model == CloudModel::OpacityPerLeaf && s.estimator == LightEstimator::LightCache;
}

}  // namespace oc
