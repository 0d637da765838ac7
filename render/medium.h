// The physical medium (docs/method.md, section 7), written once for both backends: extinction
// sigma_t per world unit, constant inside each leaf (times the leaf's coverage with
// Density::Coverage), zero outside the leaves. Along a ray the optical depth is piecewise linear
// in t, so it is read off the traversal's leaf intervals exactly: transmittance is
// exp(-optical depth) (no tracking noise) and a free-flight distance is sampled by inverting it
// inside the leaf where it falls (no majorant, no null collisions, no ray marching).
//
// Precision: the traversal decides which leaves a ray passes (octree/traversal.h); the chord of
// each is recomputed here in double from the leaf's box (planes root_min + k * resolution, the
// traversal's planes) and the ray's float values, and the optical depth is summed in double. The
// float traversal's own t (relative error about 2^-24 of |t|) would cost sigma_t * 2^-24 |t| of
// optical depth per leaf: 2e-3 at sigma_t = 1e4 and |t| = 3.
#pragma once

#include <cmath>
#include <cstdint>

#include "base/exact_math.h"
#include "base/hostdev.h"
#include "base/ray.h"
#include "base/rng.h"
#include "base/vec3.h"
#include "octree/octree.h"
#include "render/scene.h"

namespace oc {

constexpr float kInvFourPi = 0.0795774715459476679f;  // 1 / (4 pi)

// Henyey-Greenstein phase function, per steradian: cos_theta is the cosine between the direction
// of propagation before and after scattering (g > 0 scatters forward).
OC_HD OC_INLINE float hg_phase(float cos_theta, float g) {
  const float denom = 1.0f + g * g - 2.0f * g * cos_theta;  // >= (1 - |g|)^2 > 0 for |g| < 1
  return kInvFourPi * (1.0f - g * g) / (denom * sqrtf(denom));
}

// The cosine of a direction drawn from the Henyey-Greenstein distribution, by inverting its
// cumulative distribution; u in [0, 1).
OC_HD OC_INLINE float sample_hg_cos(float g, float u) {
  if (fabsf(g) < 1e-3f) return 1.0f - 2.0f * u;  // isotropic to within 1e-3 of the pdf
  const float s = (1.0f - g * g) / (1.0f - g + 2.0f * g * u);
  const float c = (1.0f + g * g - s * s) / (2.0f * g);
  return fminf(1.0f, fmaxf(-1.0f, c));
}

// A direction around the unit vector w with cosine cos_theta to it and a uniform azimuth.
OC_HD OC_INLINE Vec3 direction_around(const Vec3& w, float cos_theta, float u_phi) {
  const float sin_theta = sqrtf(fmaxf(0.0f, 1.0f - cos_theta * cos_theta));
  float sin_phi, cos_phi;
  sincos_turns(u_phi, sin_phi, cos_phi);  // azimuth 2 pi u_phi, the same bits on both backends
  const Vec3 a = fabsf(w.x) > 0.9f ? Vec3(0.0f, 1.0f, 0.0f) : Vec3(1.0f, 0.0f, 0.0f);
  const Vec3 t = normalize(cross(a, w));
  const Vec3 b = cross(w, t);
  return t * (sin_theta * cos_phi) + b * (sin_theta * sin_phi) + w * cos_theta;
}

// A scattered direction for light travelling along the unit vector w.
OC_HD OC_INLINE Vec3 sample_hg(const Vec3& w, float g, Rng& rng) {
  const float c = sample_hg_cos(g, rng.uniform());
  return direction_around(w, c, rng.uniform());
}

// An exponential variate of rate 1 (an optical depth to the next collision) from 48 random bits:
// the largest it can return is 48 ln 2 = 33.3, so the flight is truncated with probability
// exp(-33.3) = 3.6e-15.
OC_HD OC_INLINE double sample_optical_depth(Rng& rng) {
  const double hi = double(rng.next_u32() >> 8), lo = double(rng.next_u32() >> 8);
  const double u = (hi * 16777216.0 + lo) * (1.0 / 281474976710656.0);  // [0, 1), 2^-48 steps
  return -log1p(-u);
}

// Minimum and maximum of doubles that are never NaN here (plane parameters of a ray with a
// non-zero component, and finite or infinite bounds): one instruction on both sides (the host's
// fmin / fmax, with their NaN rules, are library calls: 7% of a physical render's instructions).
OC_HD OC_INLINE double dmin_nn(double a, double b) {
#if OC_ON_DEVICE
  return fmin(a, b);
#else
  return b < a ? b : a;
#endif
}
OC_HD OC_INLINE double dmax_nn(double a, double b) {
#if OC_ON_DEVICE
  return fmax(a, b);
#else
  return b > a ? b : a;
#endif
}

// Extinction of each leaf, per world unit.
struct LeafExtinction {
  float sigma_t;
  const uint8_t* coverage;  // per leaf, q / 255 of the leaf inside the solid; null: uniform
  const float* density;     // per leaf, a volume model's density (octree/build_grid.h); or null
  OC_HD double operator()(uint32_t leaf) const {
    if (density) return double(sigma_t) * double(density[leaf]);
    return coverage ? double(sigma_t) * (double(coverage[leaf]) * (1.0 / 255.0)) : double(sigma_t);
  }
};

// The ray in double, for exact-as-double chords through leaf boxes.
struct RayChords {
  double o[3], inv[3], root_min[3], res;
  double length;   // |d|, world units per unit of t
  bool moving[3];  // d_k != 0
  OC_HD RayChords(const OctreeHeader& h, const Ray& ray) {
    const float d[3] = {ray.d.x, ray.d.y, ray.d.z};
    o[0] = ray.o.x;
    o[1] = ray.o.y;
    o[2] = ray.o.z;
    root_min[0] = h.root_min.x;
    root_min[1] = h.root_min.y;
    root_min[2] = h.root_min.z;
    res = h.resolution;
    double l2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      moving[k] = d[k] != 0.0f;
      inv[k] = moving[k] ? 1.0 / double(d[k]) : 0.0;
      l2 += double(d[k]) * double(d[k]);
    }
    length = sqrt(l2);
  }
  // The part [t_in, t_out] of [tmin, tmax] inside the cell's box (t_out <= t_in: none). An axis
  // the ray is parallel to does not bound it: the traversal decided that coordinate exactly.
  OC_HD void interval(const uint32_t cell[3], double tmin, double tmax, double& t_in,
                      double& t_out) const {
    t_in = tmin;
    t_out = tmax;
    for (int k = 0; k < 3; ++k) {
      if (!moving[k]) continue;
      const double lo = root_min[k] + double(cell[k]) * res;
      const double a = (lo - o[k]) * inv[k], b = (lo + res - o[k]) * inv[k];
      t_in = dmax_nn(t_in, dmin_nn(a, b));
      t_out = dmin_nn(t_out, dmax_nn(a, b));
    }
  }
};

// exp(-tau) as a float, 0 past the float range.
OC_HD OC_INLINE float transmittance_of(double tau) {
  return tau < 104.0 ? float(exp(-tau)) : 0.0f;
}

// Optical depth along [tmin, tmax] of a ray; stops once it passes tau_stop (where exp(-tau) has
// no float value left, or the transmittance threshold).
//
// Russian roulette (roulette_tau > 0, a shadow ray's transmittance): the estimate is
// exp(-tau) / P, P the product of the survival probabilities so far, tracked as paid = -ln P.
// Once tau - paid passes roulette_tau (the estimate under exp(-roulette_tau)), the ray survives
// with probability exp(-(tau - paid - roulette_tau)) and then pays that excess, so a survivor's
// estimate is exp(-roulette_tau) again; a ray that does not survive reports 0. Each round keeps
// the expectation (p * estimate / p), so the transmittance is unbiased; a ray deep in a thick
// cloud stops after about one more unit of optical depth instead of walking to the light.
struct OpticalDepthVisitor {
  RayChords chords;
  LeafExtinction sigma;
  double tmin, tmax, tau_stop;
  double tau = 0.0;
  double roulette_tau = 0.0;  // 0: no roulette
  Rng roulette{0};            // its own stream (the path's draws stay as they are)
  double paid = 0.0;          // -ln of the survival probability so far
  bool killed = false;        // lost a round: the estimate is 0
  OC_HD bool operator()(uint32_t leaf, float, float, const uint32_t* cell) {
    double t_in, t_out;
    chords.interval(cell, tmin, tmax, t_in, t_out);
    if (t_out > t_in) tau += sigma(leaf) * (t_out - t_in) * chords.length;
    if (roulette_tau > 0.0) {
      const double excess = tau - paid - roulette_tau;
      if (excess > 0.0) {
        if (!(double(roulette.uniform()) < exp(-excess))) {
          killed = true;
          return false;
        }
        paid += excess;
      }
    }
    return tau < tau_stop;
  }
  // The transmittance's estimate: exp(-tau) / P, 0 past the cutoff or for a ray that lost.
  OC_HD float transmittance() const {
    return killed || !(tau < tau_stop) ? 0.0f : transmittance_of(tau - paid);
  }
};

// Free flight: walks the leaves accumulating optical depth until it reaches `target`; the
// collision's t is then found inside that leaf by inverting the linear optical depth there.
struct FreeFlightVisitor {
  RayChords chords;
  LeafExtinction sigma;
  double tmin, tmax, target;
  double tau = 0.0;
  double t_hit = -1.0;  // the collision (>= 0), or -1: the ray left [tmin, tmax] first
  OC_HD bool operator()(uint32_t leaf, float, float, const uint32_t* cell) {
    double t_in, t_out;
    chords.interval(cell, tmin, tmax, t_in, t_out);
    if (!(t_out > t_in)) return true;
    const double rate = sigma(leaf) * chords.length;  // optical depth per unit of t
    const double dtau = rate * (t_out - t_in);
    if (tau + dtau < target || !(rate > 0.0)) {  // an empty leaf (coverage 0) never collides
      tau += dtau;
      return true;
    }
    const double t = t_in + (target - tau) / rate;
    t_hit = dmin_nn(dmax_nn(t, t_in), t_out);
    return false;
  }
};

// The optical depth past which a transmittance counts as 0: where float has no value left, or
// -ln(threshold) when the transmittance threshold is on.
OC_HD OC_INLINE double tau_cutoff(float threshold) {
  return threshold > 0.0f ? -log(double(threshold)) : 110.0;
}

}  // namespace oc
