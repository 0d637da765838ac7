// Persistent threads that regenerate finished paths in place (issue 20): a pass over the film is
// a queue of pixels (in the 8 x 4 tile order of render/pixel_tiles.h); a launch of as many
// threads as the card holds at once takes pixels from it one at a time through an atomic
// counter, and a thread whose path ends starts its pixel's next sample, or the next pixel, in the
// same loop iteration, so that the lanes of a warp keep tracing events of different paths
// together instead of waiting for the longest path of the warp (the megakernel, one pixel a
// thread: in a thick cloud a path scatters from 0 to 1024 times).
//
// The values are the megakernel's to the bit: each sample is the same path_begin and the same
// path_step_for calls (render/integrator.h) with the pixel's own random stream, and a pixel's
// samples are summed in the same order in double before they are added to the film (one thread
// owns a pixel for the whole pass). GpuRender.RegeneratingPathsEqualTheMegakernel checks it.
// Device code, and the host launcher below.
#pragma once

#include <cooperative_groups.h>
#include <cuda_runtime.h>

#include <cstdint>

#include "octree/cuda/cuda_check.h"
#include "octree/cuda/device_buffer.h"
#include "render/film.h"
#include "render/integrator.h"
#include "render/pixel_tiles.h"

namespace oc {

template <CloudModel M, bool G>
struct RegeneratingPass {
  RenderParams params;
  FilmView film;          // device memory; pixels of the film (a band of rows or all)
  uint32_t first_sample;  // samples already in the film
  uint32_t samples;       // samples to add to every pixel this pass
  uint32_t* counter;      // device memory: the next queue slot (0 at the launch)
  uint32_t slots;         // tiled_launch_size(film.width, film.height)

  // The next film pixel of the queue for the calling thread, or false once the queue is empty.
  // The lanes that ask together take consecutive slots with one atomic (the leader's), so they
  // get neighbouring pixels of one tile.
  __device__ bool next_pixel(uint32_t& pixel) const {
    namespace cg = cooperative_groups;
    for (;;) {
      const cg::coalesced_group g = cg::coalesced_threads();
      uint32_t base = 0;
      if (g.thread_rank() == 0) base = atomicAdd(counter, g.size());
      base = g.shfl(base, 0);
      const uint32_t slot = base + g.thread_rank();
      if (slot >= slots) return false;
      uint32_t x, y;
      if (tile_pixel(slot, film.width, film.height, x, y)) {
        pixel = y * film.width + x;
        return true;
      }
    }
  }

  __device__ void run() const {
    const uint32_t w = uint32_t(params.camera.width);
    const uint32_t n0 = params.sample_offset + first_sample;
    uint32_t pixel;
    if (!next_pixel(pixel)) return;
    uint32_t q = pixel + params.pixel_offset;  // pixel of the whole image
    uint32_t s = 0;                            // the pixel's sample in this pass
    double pass[kFilmSlots] = {0.0, 0.0, 0.0, 0.0};
    PathState st = path_begin(params, int(q % w), int(q / w), n0);
    for (;;) {
      path_step_for<M, G>(params, st);
      if (st.alive) continue;
      accumulate_sample(pass, st.radiance);
      if (++s < samples) {
        st = path_begin(params, int(q % w), int(q / w), n0 + s);
        continue;
      }
      double* a = film.pixel(pixel);
      for (uint32_t c = 0; c < kFilmSlots; ++c) a[c] += pass[c];
      if (!next_pixel(pixel)) return;
      q = pixel + params.pixel_offset;
      s = 0;
      for (uint32_t c = 0; c < kFilmSlots; ++c) pass[c] = 0.0;
      st = path_begin(params, int(q % w), int(q / w), n0);
    }
  }
};

// Regs: the kernel's register cap (__maxnreg__), so that one build can measure several.
template <CloudModel M, bool G, int Regs>
__global__ void __maxnreg__(Regs) regenerating_pass(const RegeneratingPass<M, G> k) {
  k.run();
}

// The register caps a build carries for the regenerating kernels (OC_CUDA_REGEN_REGS picks one;
// BENCHMARKS.md has the measurement that chose the default).
constexpr int kRegenRegCaps[] = {64, 80, 96, 128};

class RegeneratingPaths {
 public:
  // Adds `samples` samples to every pixel of the film; the physical medium and the opacity model,
  // beauty only (the AOVs take one traversal a sample: nothing to regenerate).
  void render(const RenderParams& p, const FilmView& film, uint32_t first, uint32_t samples,
              int block, int regs, cudaStream_t stream) {
    counter_.resize(1, "the path queue's counter");
    CUDA_CHECK(cudaMemsetAsync(counter_.get(), 0, sizeof(uint32_t), stream));
    const uint32_t slots = uint32_t(tiled_launch_size(film.width, film.height));
    if (p.scene.model == CloudModel::Physical) {
      if (p.density)
        launch<CloudModel::Physical, true>(p, film, first, samples, slots, block, regs, stream);
      else
        launch<CloudModel::Physical, false>(p, film, first, samples, slots, block, regs, stream);
    } else {
      if (p.density)
        launch<CloudModel::OpacityPerLeaf, true>(p, film, first, samples, slots, block, regs,
                                                 stream);
      else
        launch<CloudModel::OpacityPerLeaf, false>(p, film, first, samples, slots, block, regs,
                                                  stream);
    }
  }

 private:
  template <CloudModel M, bool G>
  void launch(const RenderParams& p, const FilmView& film, uint32_t first, uint32_t samples,
              uint32_t slots, int block, int regs, cudaStream_t stream) {
    const RegeneratingPass<M, G> k{p, film, first, samples, counter_.get(), slots};
    switch (regs) {
      case 80:
        return launch_with(regenerating_pass<M, G, 80>, k, slots, block, stream);
      case 96:
        return launch_with(regenerating_pass<M, G, 96>, k, slots, block, stream);
      case 128:
        return launch_with(regenerating_pass<M, G, 128>, k, slots, block, stream);
      default:
        return launch_with(regenerating_pass<M, G, 64>, k, slots, block, stream);
    }
  }

  // As many blocks as the card runs at once (occupancy of this kernel at this block size), or
  // fewer when the film has fewer pixels.
  template <class K>
  void launch_with(void (*kernel)(K), const K& k, uint32_t slots, int block, cudaStream_t stream) {
    if (sms_ == 0) {
      int device = 0;
      CUDA_CHECK(cudaGetDevice(&device));
      CUDA_CHECK(cudaDeviceGetAttribute(&sms_, cudaDevAttrMultiProcessorCount, device));
    }
    int per_sm = 0;
    CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&per_sm, kernel, block, 0));
    if (per_sm < 1) per_sm = 1;
    const uint64_t needed = (uint64_t(slots) + uint64_t(block) - 1) / uint64_t(block);
    uint64_t grid = uint64_t(per_sm) * uint64_t(sms_);
    if (grid > needed) grid = needed;
    if (grid == 0) return;
    kernel<<<uint32_t(grid), block, 0, stream>>>(k);
    CUDA_CHECK_LAUNCH("regenerating paths");
  }

  DeviceBuffer<uint32_t> counter_;
  int sms_ = 0;
};

}  // namespace oc
