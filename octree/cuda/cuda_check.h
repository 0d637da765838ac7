// CUDA error checks with file and line. Host code only.
#pragma once

#include <cuda_runtime.h>

#include <string>

#include "base/check.h"

namespace oc {

[[noreturn]] inline void cuda_fail(cudaError_t e, const char* what, const char* file, int line) {
  throw Error(std::string("CUDA error: ") + what + ": " + cudaGetErrorString(e) + " (" +
              cudaGetErrorName(e) + ") at " + file + ":" + std::to_string(line));
}

}  // namespace oc

#define CUDA_CHECK(call)                                                         \
  do {                                                                           \
    const cudaError_t oc_e_ = (call);                                            \
    if (oc_e_ != cudaSuccess) ::oc::cuda_fail(oc_e_, #call, __FILE__, __LINE__); \
  } while (0)

namespace oc {
// After a launch of the kernel called `name`: the launch error always, and in debug builds
// (OC_CUDA_SYNC_CHECK) the kernel's own errors after a full synchronise; the message names the
// kernel.
inline void cuda_check_launch(const char* name, const char* file, int line) {
  cudaError_t e = cudaGetLastError();
#if defined(OC_CUDA_SYNC_CHECK)
  if (e == cudaSuccess) e = cudaDeviceSynchronize();
#endif
  if (e != cudaSuccess) cuda_fail(e, (std::string("kernel '") + name + "'").c_str(), file, line);
}
}  // namespace oc

#define CUDA_CHECK_LAUNCH(name) ::oc::cuda_check_launch((name), __FILE__, __LINE__)
