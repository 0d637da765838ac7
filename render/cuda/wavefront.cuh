// The report's design, for comparison with the megakernel: paths live in device memory between
// step kernels (one traversal a step: a path's ray or its pending shadow ray), and after each
// step the live ones are compacted into the next queue (stream compaction with an atomic
// counter). Same per-step code as the megakernel (path_step).
#pragma once

#include <cuda_runtime.h>

#include "octree/cuda/device_buffer.h"
#include "octree/cuda/launch.cuh"
#include "render/integrator.h"
#include "render/kernels.h"

namespace oc {

struct WavefrontGenerate {
  RenderParams params;
  PathState* paths;
  uint32_t* queue;
  uint32_t sample;                                    // index in the progressive sequence
  __device__ void operator()(uint32_t pixel) const {  // pixel of the film
    const int w = params.camera.width;
    const uint32_t q = pixel + params.pixel_offset;  // pixel of the whole image
    paths[pixel] = path_begin(params, int(q % uint32_t(w)), int(q / uint32_t(w)), sample);
    queue[pixel] = pixel;
  }
};

template <bool G>  // a volume model's densities (render/integrator.h, leaf_extinction)
struct WavefrontStep {
  RenderParams params;
  PathState* paths;
  const uint32_t* in;
  uint32_t* out;
  uint32_t* out_count;
  FilmView film;
  __device__ void operator()(uint32_t k) const {
    const uint32_t id = in[k];
    PathState st = paths[id];
    path_step_with<G>(params, st);
    if (st.alive) {
      paths[id] = st;
      out[atomicAdd(out_count, 1u)] = id;
      return;
    }
    // One path per pixel per wave: no other writer.
    accumulate_sample(film.pixel(id), st.radiance);
  }
};

// Adds `samples` samples per pixel, one wave of width * height paths per sample.
class Wavefront {
 public:
  void render(const RenderParams& params, const FilmView& film, uint32_t first_sample,
              uint32_t samples, int block, cudaStream_t stream) {
    const uint32_t n = film.width * film.height;  // the film's pixels (a band of rows or all)
    paths_.resize(n, "the wavefront's path states");
    queue_a_.resize(n, "the wavefront's queues");
    queue_b_.resize(n, "the wavefront's queues");
    counter_.resize(1, "the wavefront's counter");
    for (uint32_t s = 0; s < samples; ++s) {
      cuda_parallel_for(n,
                        WavefrontGenerate{params, paths_.get(), queue_a_.get(),
                                          params.sample_offset + first_sample + s},
                        block, stream, "wavefront generate");
      uint32_t live = n;
      uint32_t* in = queue_a_.get();
      uint32_t* out = queue_b_.get();
      while (live > 0) {
        CUDA_CHECK(cudaMemsetAsync(counter_.get(), 0, sizeof(uint32_t), stream));
        if (params.density)
          cuda_parallel_for(
              live, WavefrontStep<true>{params, paths_.get(), in, out, counter_.get(), film}, block,
              stream, "wavefront step");
        else
          cuda_parallel_for(
              live, WavefrontStep<false>{params, paths_.get(), in, out, counter_.get(), film},
              block, stream, "wavefront step");
        CUDA_CHECK(cudaMemcpyAsync(&live, counter_.get(), sizeof(uint32_t), cudaMemcpyDeviceToHost,
                                   stream));
        CUDA_CHECK(cudaStreamSynchronize(stream));
        uint32_t* t = in;
        in = out;
        out = t;
      }
    }
  }

 private:
  DeviceBuffer<PathState> paths_;
  DeviceBuffer<uint32_t> queue_a_, queue_b_, counter_;
};

}  // namespace oc
