// One generic launch for every kernel functor of render/kernels.h: thread i runs kernel(i).
#pragma once

#include <cstdint>

#include "octree/cuda/cuda_check.h"

namespace oc {

template <class Kernel>
__global__ void for_each_index(uint32_t n, const Kernel kernel) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) kernel(i);
}

template <class Kernel>
void cuda_parallel_for(uint32_t n, const Kernel& kernel, int block, cudaStream_t stream,
                       const char* name) {
  if (n == 0) return;
  const uint32_t grid = uint32_t((uint64_t(n) + uint64_t(block) - 1) / uint64_t(block));
  for_each_index<<<grid, block, 0, stream>>>(n, kernel);
  CUDA_CHECK_LAUNCH(name);
}

// The same launch under a register cap of the kernel's own (__maxnreg__, in place of the build's
// -maxrregcount), for kernels whose cap is chosen by measurement (render/cuda/cuda_renderer.cu).
template <int Regs, class Kernel>
__global__ void __maxnreg__(Regs) for_each_index_capped(uint32_t n, const Kernel kernel) {
  const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) kernel(i);
}

template <int Regs, class Kernel>
void cuda_parallel_for_capped(uint32_t n, const Kernel& kernel, int block, cudaStream_t stream,
                              const char* name) {
  if (n == 0) return;
  const uint32_t grid = uint32_t((uint64_t(n) + uint64_t(block) - 1) / uint64_t(block));
  for_each_index_capped<Regs><<<grid, block, 0, stream>>>(n, kernel);
  CUDA_CHECK_LAUNCH(name);
}

}  // namespace oc
