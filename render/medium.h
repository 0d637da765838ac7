// The physical medium (docs/method.md, section 7), written once for both backends: extinction
// sigma_t per world unit, constant inside each leaf (times the leaf's coverage with
// Density::Coverage, or a volume model's density), zero outside the leaves; or, for a volume
// built with linear interpolation, sigma_t times the trilinear blend of the leaf's 8 corner
// densities, whose optical depth along a chord is the integral of a cubic (exact, no sampling).
// Along a ray the optical depth is piecewise linear in t (piecewise quartic, for linear
// interpolation), so it is read off the traversal's leaf intervals exactly: transmittance is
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
  // A linearly interpolated volume's 8 corner densities a leaf (Octree::density_corners), or
  // null: the extinction inside a leaf is then sigma_t times their trilinear blend (the
  // visitors below integrate trilinear_chord instead of calling operator()).
  const float* corners = nullptr;
  OC_HD double operator()(uint32_t leaf) const {
    if (density) return double(sigma_t) * double(density[leaf]);
    return coverage ? double(sigma_t) * (double(coverage[leaf]) * (1.0 / 255.0)) : double(sigma_t);
  }
};

// The ray in double, for exact-as-double chords through leaf boxes.
struct RayChords {
  double o[3], dir[3], inv[3], root_min[3], res, inv_res;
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
    inv_res = 1.0 / h.resolution;
    double l2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      moving[k] = d[k] != 0.0f;
      dir[k] = d[k];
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

// The trilinear density along a chord, as a cubic in the chord's parameter s in [0, 1]:
// density(s) = c[0] + c[1] s + c[2] s^2 + c[3] s^3 (exact in real arithmetic: each axis's weight
// is linear in s, so the blend of 8 corners is a product of three linear factors).
struct ChordCubic {
  double c[4];
  // The integral of the density over [0, s] (s in [0, 1]); over the chord: integral(1).
  OC_HD double integral(double s) const {
    return s * (c[0] + s * (0.5 * c[1] + s * (c[2] * (1.0 / 3.0) + s * 0.25 * c[3])));
  }
  OC_HD double at(double s) const { return c[0] + s * (c[1] + s * (c[2] + s * c[3])); }
  // The s in [0, 1] where integral(s) = y, for 0 <= y <= integral(1): Newton's method on the
  // non-decreasing integral, kept inside a shrinking bracket (bisection where Newton leaves it or
  // the density is 0); to double rounding within at most 64 steps (a handful in practice).
  OC_HD double solve(double y) const {
    const double total = integral(1.0);
    double lo = 0.0, hi = 1.0;
    double s = total > 0.0 ? dmin_nn(1.0, y / total) : 0.5;
    for (int i = 0; i < 64; ++i) {
      const double g = integral(s) - y;
      if (g > 0.0)
        hi = s;
      else
        lo = s;
      const double f = at(s);
      double next = f > 0.0 ? s - g / f : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (next == s || hi - lo <= 1e-15) return next;
      s = next;
    }
    return s;
  }
};

// The cubic of the trilinear blend of the 8 corner values v (corner x + 2 y + 4 z) along the
// chord [t_in, t_out] of a ray through the leaf cell `cell`: the local coordinates (0 to 1 across
// the leaf) run linearly from a at t_in to a + b at t_out, clamped into the leaf.
OC_HD OC_INLINE ChordCubic trilinear_chord(const RayChords& ch, const uint32_t cell[3],
                                           const float* v, double t_in, double t_out) {
  double a[3], b[3];
  for (int k = 0; k < 3; ++k) {
    const double lo = ch.root_min[k] + double(cell[k]) * ch.res;
    const double u0 = (ch.o[k] + t_in * ch.dir[k] - lo) * ch.inv_res;
    const double u1 = (ch.o[k] + t_out * ch.dir[k] - lo) * ch.inv_res;
    a[k] = dmin_nn(1.0, dmax_nn(0.0, u0));
    b[k] = dmin_nn(1.0, dmax_nn(0.0, u1)) - a[k];
  }
#if OC_ON_DEVICE
  // Two 16-byte loads (a leaf's 8 corners are 32 bytes, 32-byte aligned in the device buffer).
  const float4 va = __ldg(reinterpret_cast<const float4*>(v));
  const float4 vb = __ldg(reinterpret_cast<const float4*>(v) + 1);
  const float w[8] = {va.x, va.y, va.z, va.w, vb.x, vb.y, vb.z, vb.w};
#else
  const float* w = v;
#endif
  // Along x: four linear polynomials p[yz] = v0 + (v1 - v0) (a_x + b_x s).
  double p0[4], p1[4];
  for (int j = 0; j < 4; ++j) {
    const double v0 = w[2 * j], dv = double(w[2 * j + 1]) - v0;
    p0[j] = v0 + dv * a[0];
    p1[j] = dv * b[0];
  }
  // Along y: two quadratics q[z] = p[0z] + (p[1z] - p[0z]) (a_y + b_y s).
  double q[2][3];
  for (int z = 0; z < 2; ++z) {
    const double d0 = p0[2 * z + 1] - p0[2 * z], d1 = p1[2 * z + 1] - p1[2 * z];
    q[z][0] = p0[2 * z] + d0 * a[1];
    q[z][1] = p1[2 * z] + d0 * b[1] + d1 * a[1];
    q[z][2] = d1 * b[1];
  }
  // Along z: the cubic q[0] + (q[1] - q[0]) (a_z + b_z s).
  const double e0 = q[1][0] - q[0][0], e1 = q[1][1] - q[0][1], e2 = q[1][2] - q[0][2];
  ChordCubic r;
  r.c[0] = q[0][0] + e0 * a[2];
  r.c[1] = q[0][1] + e0 * b[2] + e1 * a[2];
  r.c[2] = q[0][2] + e1 * b[2] + e2 * a[2];
  r.c[3] = e2 * b[2];
  return r;
}

// exp(-tau) as a float, 0 past the float range.
OC_HD OC_INLINE float transmittance_of(double tau) {
  return tau < 104.0 ? float(exp(-tau)) : 0.0f;
}

// The optical depth of a leaf along its chord [t_in, t_out] (t_out > t_in) of the ray.
OC_HD OC_INLINE double chord_optical_depth(const RayChords& chords, const LeafExtinction& sigma,
                                           uint32_t leaf, const uint32_t* cell, double t_in,
                                           double t_out) {
  if (sigma.corners)
    return double(sigma.sigma_t) * (t_out - t_in) * chords.length *
           trilinear_chord(chords, cell, sigma.corners + 8 * size_t(leaf), t_in, t_out)
               .integral(1.0);
  return sigma(leaf) * (t_out - t_in) * chords.length;
}

// The state of an optical-depth walk (OpticalDepthVisitor, MediumVisitor): tau so far, and the
// shadow rays' Russian roulette.
//
// Russian roulette (roulette_tau > 0, a shadow ray's transmittance): the estimate is
// exp(-tau) / P, P the product of the survival probabilities so far, tracked as paid = -ln P.
// Once tau - paid passes roulette_tau (the estimate under exp(-roulette_tau)), the ray survives
// with probability exp(-(tau - paid - roulette_tau)) and then pays that excess, so a survivor's
// estimate is exp(-roulette_tau) again; a ray that does not survive reports 0. Each round keeps
// the expectation (p * estimate / p), so the transmittance is unbiased; a ray deep in a thick
// cloud stops after about one more unit of optical depth instead of walking to the light.
struct DepthWalk {
  double tau_stop;
  double tau = 0.0;
  double roulette_tau = 0.0;  // 0: no roulette
  Rng roulette{0};            // its own stream (the path's draws stay as they are)
  double paid = 0.0;          // -ln of the survival probability so far
  bool killed = false;        // lost a round: the estimate is 0
  // One leaf (its chord [t_in, t_out], empty when t_out <= t_in); false: the walk stops.
  OC_HD OC_HOST_INLINE inline bool leaf(const RayChords& chords, const LeafExtinction& sigma,
                                        uint32_t index, const uint32_t* cell, double t_in,
                                        double t_out) {
    if (t_out > t_in) tau += chord_optical_depth(chords, sigma, index, cell, t_in, t_out);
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

// The state of a free flight (MediumVisitor with flight set): optical depth accumulated until
// it reaches `target`; the collision's t is then found inside that leaf by inverting the optical
// depth there (linear in t, or the cubic's integral for a linear volume).
struct FlightWalk {
  double target;
  double tau = 0.0;
  double t_hit = -1.0;  // the collision (>= 0), or -1: the ray left [tmin, tmax] first
  // One leaf (its chord [t_in, t_out]); false: the collision is in it.
  OC_HD OC_HOST_INLINE inline bool leaf(const RayChords& chords, const LeafExtinction& sigma,
                                        uint32_t index, const uint32_t* cell, double t_in,
                                        double t_out) {
    if (!(t_out > t_in)) return true;
    if (sigma.corners) {  // a linear volume: invert the cubic's integral inside the leaf
      const ChordCubic f =
          trilinear_chord(chords, cell, sigma.corners + 8 * size_t(index), t_in, t_out);
      const double k = double(sigma.sigma_t) * (t_out - t_in) * chords.length;
      const double dtau = k * f.integral(1.0);
      if (tau + dtau < target || !(dtau > 0.0)) {
        tau += dtau;
        return true;
      }
      t_hit = dmin_nn(dmax_nn(t_in + f.solve((target - tau) / k) * (t_out - t_in), t_in), t_out);
      return false;
    }
    const double rate = sigma(index) * chords.length;  // optical depth per unit of t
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

// Optical depth along [tmin, tmax] of a ray; stops once it passes tau_stop (where exp(-tau) has
// no float value left, or the transmittance threshold), with the roulette of DepthWalk when
// roulette_tau > 0.
struct OpticalDepthVisitor {
  RayChords chords;
  LeafExtinction sigma;
  double tmin, tmax;
  DepthWalk walk;
  OC_HD OC_HOST_INLINE inline bool operator()(uint32_t leaf, float, float, const uint32_t* cell) {
    double t_in, t_out;
    chords.interval(cell, tmin, tmax, t_in, t_out);
    return walk.leaf(chords, sigma, leaf, cell, t_in, t_out);
  }
  OC_HD float transmittance() const { return walk.transmittance(); }
};

// A free flight or an optical-depth walk, chosen per ray: the physical path's free flights and
// shadow rays go through one traversal call site (render/integrator.h, path_step_for), so that
// the lanes of a warp tracing either step through the same loop together (issue 20).
struct MediumVisitor {
  RayChords chords;
  LeafExtinction sigma;
  double tmin, tmax;
  bool flight;  // true: flight (FlightWalk), false: depth (DepthWalk)
  FlightWalk flight_walk;
  DepthWalk depth_walk;
  OC_HD OC_HOST_INLINE inline bool operator()(uint32_t leaf, float, float, const uint32_t* cell) {
    double t_in, t_out;
    chords.interval(cell, tmin, tmax, t_in, t_out);
    return flight ? flight_walk.leaf(chords, sigma, leaf, cell, t_in, t_out)
                  : depth_walk.leaf(chords, sigma, leaf, cell, t_in, t_out);
  }
};

// The optical depth past which a transmittance counts as 0: where float has no value left, or
// -ln(threshold) when the transmittance threshold is on.
OC_HD OC_INLINE double tau_cutoff(float threshold) {
  return threshold > 0.0f ? -log(double(threshold)) : 110.0;
}

}  // namespace oc
