// Compiled once per variant (tests/gpu/gpu_tests.cmake, sample_values_*.cu): OC_SAMPLE_VALUES_FN
// names the entry point, the including file's compile options the code-generation settings.
#include "octree/cuda/device_buffer.h"
#include "octree/cuda/launch.cuh"
#include "tests/gpu/sample_values.h"

namespace oc {

namespace {

struct SampleValuesKernel {
  RenderParams params;
  float* out;
  uint32_t first;   // first sample number of this launch
  uint32_t count;   // samples this launch (looped inside the thread)
  uint32_t stride;  // samples per pixel in `out`
  uint32_t offset;  // index of `first` within a pixel's samples in `out`
  OC_HD void operator()(uint32_t pixel) const {
    const int w = params.camera.width;
    const int i = int(pixel % uint32_t(w)), j = int(pixel / uint32_t(w));
    for (uint32_t s = 0; s < count; ++s) {
      const Vec3 v = render_sample(params, i, j, first + s);
      float* o = out + (size_t(pixel) * stride + offset + s) * 3;
      o[0] = v.x;
      o[1] = v.y;
      o[2] = v.z;
    }
  }
};

}  // namespace

void OC_SAMPLE_VALUES_FN(const Octree& tree, RenderParams params, uint32_t first, uint32_t samples,
                         bool looped, std::vector<float>& out) {
  // What the traversal reads, as the renderer uploads it: the 64-tree's upper levels and the
  // bricks (octree/tree64.h).
  DeviceBuffer<OctreeBrick> upper;
  DeviceBuffer<OctreeBrick> bricks;
  if (!tree.upper64.empty()) upper.upload(tree.upper64.data(), tree.upper64.size(), "upper levels");
  bricks.upload(tree.bricks.data(), tree.bricks.size(), "octree bricks");
  params.tree = OctreeView{tree.header, nullptr, bricks.get(), tree.brick_base, upper.get()};
  params.light_cache = nullptr;
  const uint32_t pixels = uint32_t(params.camera.width) * uint32_t(params.camera.height);
  DeviceBuffer<float> d_out;
  d_out.resize(size_t(pixels) * samples * 3, "sample values");
  if (looped) {
    cuda_parallel_for(pixels, SampleValuesKernel{params, d_out.get(), first, samples, samples, 0},
                      64, nullptr, "sample values (looped)");
  } else {
    for (uint32_t s = 0; s < samples; ++s)
      cuda_parallel_for(pixels, SampleValuesKernel{params, d_out.get(), first + s, 1, samples, s},
                        64, nullptr, "sample values (one a thread)");
  }
  CUDA_CHECK(cudaDeviceSynchronize());
  out.resize(d_out.size());
  CUDA_CHECK(
      cudaMemcpy(out.data(), d_out.get(), out.size() * sizeof(float), cudaMemcpyDeviceToHost));
}

}  // namespace oc
