// One source for CPU and GPU: OC_HD marks functions compiled for both the host and, under nvcc,
// the device. Without nvcc the macros are empty and every header is plain C++17.
#pragma once

#if defined(__CUDACC__)
#define OC_HD __host__ __device__
#define OC_DEVICE __device__
#define OC_INLINE __forceinline__
#else
#define OC_HD
#define OC_DEVICE
#define OC_INLINE inline
#endif

// OC_HOST_INLINE: a function the host compiler must inline too (a visitor called once a leaf,
// whose call the compiler left out of line: BENCHMARKS.md, session 16); nvcc inlines device
// functions by its own measure.
#if defined(__GNUC__) && !defined(__CUDA_ARCH__)
#define OC_HOST_INLINE __attribute__((always_inline))
#else
#define OC_HOST_INLINE
#endif

#if defined(__CUDA_ARCH__)
#define OC_ON_DEVICE 1
#else
#define OC_ON_DEVICE 0
#endif
