// Points on the light's sphere for the light cache (render/kernels.h, LightCacheKernel): the
// first two dimensions of the Sobol sequence, digitally shifted per leaf, mapped to the sphere by
// the same area-preserving map as sample_light (render/integrator.h). Host and device code.
//
// Why these points: each one is uniform on the sphere on its own (the shift is uniform random
// bits, and a digital shift of any point is uniform), so a mean over them has exactly the
// expectation of the shadow-ray estimator; and any prefix of 2^m points is a (0, m, 2)-net, one
// point in every elementary interval of area 2^-m of the unit square, so a prefix spreads over
// the light as evenly as a stratified pattern and the first few points probe the whole sphere.
#pragma once

#include <cstdint>

#include "base/exact_math.h"
#include "base/hostdev.h"
#include "base/vec3.h"

namespace oc {

OC_HD OC_INLINE uint32_t reverse_bits(uint32_t v) {
#ifdef __CUDA_ARCH__
  return __brev(v);
#else
  v = ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
  v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
  v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
  v = ((v >> 8) & 0x00ff00ffu) | ((v & 0x00ff00ffu) << 8);
  return (v >> 16) | (v << 16);
#endif
}

// The Sobol sequence's second dimension (primitive polynomial x + 1: direction numbers
// v_1 = 2^31, v_{i+1} = v_i xor v_i / 2), as 32 bits.
OC_HD OC_INLINE uint32_t sobol_second(uint32_t k) {
  uint32_t r = 0;
  for (uint32_t v = 1u << 31; k != 0; k >>= 1, v ^= v >> 1)
    if (k & 1u) r ^= v;
  return r;
}

// 32 bits to [0, 1) with the 24 bits a float holds exactly (as Rng::uniform).
OC_HD OC_INLINE float unit_from_bits(uint32_t bits) {
  return float(bits >> 8) * (1.0f / 16777216.0f);
}

// (u1, u2) in [0, 1)^2 to a point of the sphere (centre, radius; world units), uniform by area:
// z = 1 - 2 u1, azimuth 2 pi u2.
OC_HD OC_INLINE Vec3 sphere_point(const Vec3& centre, float radius, float u1, float u2) {
  const float z = 1.0f - 2.0f * u1;
  const float rxy = sqrtf(fmaxf(0.0f, 1.0f - z * z));
  float sin_phi, cos_phi;
  sincos_turns(u2, sin_phi, cos_phi);  // azimuth 2 pi u2, the same bits on both backends
  return centre + Vec3(rxy * cos_phi, rxy * sin_phi, z) * radius;
}

// Point k of the sequence shifted by (shift1, shift2): uniform on the sphere for uniform shifts.
OC_HD OC_INLINE Vec3 light_point(const Vec3& centre, float radius, uint32_t k, uint32_t shift1,
                                 uint32_t shift2) {
  return sphere_point(centre, radius, unit_from_bits(reverse_bits(k) ^ shift1),
                      unit_from_bits(sobol_second(k) ^ shift2));
}

}  // namespace oc
