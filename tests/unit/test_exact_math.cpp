// base/exact_math.h: sincos_turns, the azimuth's sine and cosine computed the same way on both
// backends (the GPU half: tests/gpu, GpuRender.LightCacheIdenticalToCpu). Here its accuracy
// against long double over the whole turn, its exact values at the quarter turns, and its range
// reduction for inputs outside [0, 1).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "base/exact_math.h"

namespace oc {
namespace {

// Distance in float ulps of the value v from the exact value e (ulp at e, at least the ulp of
// 2^-24 so values near zero are measured on the scale of 1).
double ulps(float v, long double e) {
  const long double ulp = std::ldexp(1.0L, std::max(std::ilogb(double(e)), -24) - 23);
  return double(std::fabs((long double)v - e) / ulp);
}

TEST(ExactMath, SincosTurnsWithinFourUlpsOverTheWholeTurn) {
  const long double two_pi = 6.283185307179586476925286766559L;
  double worst_s = 0, worst_c = 0, worst_norm = 0;
  // Every 24-bit value of [0, 1) that a random number maps to (Rng::uniform), strided.
  for (uint32_t i = 0; i < (1u << 24); i += 7) {
    const float u = float(i) * (1.0f / 16777216.0f);
    float s, c;
    sincos_turns(u, s, c);
    const long double a = two_pi * (long double)u;
    worst_s = std::max(worst_s, ulps(s, std::sin(a)));
    worst_c = std::max(worst_c, ulps(c, std::cos(a)));
    worst_norm = std::max(worst_norm, std::fabs(double(s) * s + double(c) * c - 1.0));
  }
  EXPECT_LT(worst_s, 4.0);
  EXPECT_LT(worst_c, 4.0);
  EXPECT_LT(worst_norm, 4e-7);
  std::printf("[ info     ] sincos_turns: worst sin %.2f ulp, cos %.2f ulp, |s^2+c^2-1| %.2g\n",
              worst_s, worst_c, worst_norm);
}

TEST(ExactMath, SincosTurnsExactAtTheQuarterTurns) {
  const float want[4][2] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}};
  for (int q = 0; q < 4; ++q) {
    float s, c;
    sincos_turns(0.25f * float(q), s, c);
    EXPECT_EQ(std::fabs(s), std::fabs(want[q][0])) << q;
    EXPECT_EQ(s == 0.0f ? 0.0f : s, want[q][0]) << q;
    EXPECT_EQ(c == 0.0f ? 0.0f : c, want[q][1]) << q;
  }
}

TEST(ExactMath, SincosTurnsReducesWholeTurnsExactly) {
  // u and u + n (n whole turns, exact in float for these u) give the same bits, and negative u
  // the mirrored sine (to 2 ulps: at an eighth turn the two sides reduce from opposite quarters).
  for (float u : {0.0625f, 0.125f, 0.3125f, 0.5f, 0.6875f, 0.9375f}) {
    float s0, c0;
    sincos_turns(u, s0, c0);
    for (float n : {-3.0f, -1.0f, 1.0f, 2.0f, 17.0f}) {
      float s, c;
      sincos_turns(u + n, s, c);
      EXPECT_EQ(s, s0) << u << " + " << n;
      EXPECT_EQ(c, c0) << u << " + " << n;
    }
    float sn, cn;
    sincos_turns(-u, sn, cn);
    EXPECT_NEAR(sn, -s0, 2.5e-7f) << u;
    EXPECT_NEAR(cn, c0, 2.5e-7f) << u;
  }
}

}  // namespace
}  // namespace oc
