// Arithmetic that rounds the same on the host and on the device. nvcc contracts a * b + c into
// one fused multiply-add by default, the host compiler (built with -ffp-contract=off) does not;
// where the CPU reference and the CUDA backend must agree to the bit (camera rays, traversal
// set-up and plane parameters), use these: each is one IEEE operation, rounded to nearest.
#pragma once

#include <cmath>

#include "base/hostdev.h"

namespace oc {

OC_HD OC_INLINE float mul_rn(float a, float b) {
#if OC_ON_DEVICE
  return __fmul_rn(a, b);
#else
  return a * b;
#endif
}
OC_HD OC_INLINE float add_rn(float a, float b) {
#if OC_ON_DEVICE
  return __fadd_rn(a, b);
#else
  return a + b;
#endif
}
OC_HD OC_INLINE float sub_rn(float a, float b) {
#if OC_ON_DEVICE
  return __fsub_rn(a, b);
#else
  return a - b;
#endif
}
OC_HD OC_INLINE double dmul_rn(double a, double b) {
#if OC_ON_DEVICE
  return __dmul_rn(a, b);
#else
  return a * b;
#endif
}
OC_HD OC_INLINE double dadd_rn(double a, double b) {
#if OC_ON_DEVICE
  return __dadd_rn(a, b);
#else
  return a + b;
#endif
}
OC_HD OC_INLINE double dsub_rn(double a, double b) {
#if OC_ON_DEVICE
  return __dsub_rn(a, b);
#else
  return a - b;
#endif
}

// +infinity and the finiteness test, the same on host and device (no errno, no fast-math).
OC_HD OC_INLINE float oc_inf() {
#if OC_ON_DEVICE
  return __int_as_float(0x7f800000);
#else
  return INFINITY;
#endif
}
OC_HD OC_INLINE bool finite_f(float x) {
  return x - x == 0.0f;
}

// sin(2 pi u) and cos(2 pi u) (u in turns, any finite float), the same bits on the host and the
// device: CUDA's sinf/cosf and the C library's differ in the last bits, so a light point or a
// scattered direction made from the same random numbers would differ between the backends (and
// the light cache, a mean of shadow rays to such points, with it). Reduction by quarter turns,
// which is exact in float (4u and u - floor(u) are), then Taylor polynomials on
// [-pi/4, pi/4] (truncation under 2e-9, below float rounding) in single IEEE operations.
// Error against the exact values: a few float ulps (tests/unit/test_exact_math.cpp).
OC_HD OC_INLINE void sincos_turns(float u, float& s, float& c) {
  u = sub_rn(u, floorf(u));                                    // [0, 1]
  const float t = mul_rn(u, 4.0f);                             // quarter turns, exact
  const float k = floorf(add_rn(t, 0.5f));                     // nearest quarter, 0..4
  const float x = mul_rn(sub_rn(t, k), 1.57079632679489662f);  // radians, |x| <= pi/4 (+1 ulp)
  const float x2 = mul_rn(x, x);
  // sin x = x (1 - x^2/6 + x^4/120 - x^6/5040 + x^8/362880)
  float ps = add_rn(-1.0f / 5040.0f, mul_rn(x2, 1.0f / 362880.0f));
  ps = add_rn(1.0f / 120.0f, mul_rn(x2, ps));
  ps = add_rn(-1.0f / 6.0f, mul_rn(x2, ps));
  const float sx = add_rn(x, mul_rn(mul_rn(x, x2), ps));
  // cos x = 1 - x^2/2 + x^4/24 - x^6/720 + x^8/40320 - x^10/3628800
  float pc = add_rn(1.0f / 40320.0f, mul_rn(x2, -1.0f / 3628800.0f));
  pc = add_rn(-1.0f / 720.0f, mul_rn(x2, pc));
  pc = add_rn(1.0f / 24.0f, mul_rn(x2, pc));
  pc = add_rn(-0.5f, mul_rn(x2, pc));
  const float cx = add_rn(1.0f, mul_rn(x2, pc));
  switch (int(k) & 3) {
    case 0:
      s = sx;
      c = cx;
      break;
    case 1:
      s = cx;
      c = -sx;
      break;
    case 2:
      s = -sx;
      c = -cx;
      break;
    default:
      s = -cx;
      c = sx;
      break;
  }
}

}  // namespace oc
