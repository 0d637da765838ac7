// The physical medium (render/medium.h, docs/method.md section 7) against closed forms:
// - a pure absorber against the float64 chord lengths of the exact oracle's leaves on the hard
//   ray families (tests/common/exact_oracle.h), sigma_t from 1e-3 to 1e4;
// - the white furnace (albedo 1, sky 1, nothing else): every sample is exactly 1;
// - single scattering in one leaf against a 1D quadrature of sigma_s T p I / d^2 T_light;
// - Henyey-Greenstein: pdf integral, mean cosine, chi-square of the sampled cosines;
// - resolution independence of the physical transmittance, beside the report model's.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <random>
#include <vector>

#include "../common/exact_oracle.h"
#include "../common/exact_rays.h"
#include "../common/traversal_oracle.h"
#include "octree/build.h"
#include "render/integrator.h"
#include "render/renderer.h"

namespace oc {
namespace {

using namespace oc::test;

// A scene with nothing but the physical cloud and a sky of radiance `sky`.
Scene bare_physical_scene(float sigma_t, float albedo, float g, float sky) {
  Scene s;
  s.model = CloudModel::Physical;
  s.sigma_t = sigma_t;
  s.cloud_albedo = Vec3(albedo);
  s.g = g;
  s.ground = false;
  s.sphere = false;
  s.light_intensity = Vec3(0.0f);
  s.sky = Vec3(sky);
  s.max_bounces = 64;
  s.max_volume_bounces = kMaxVolumeBounces;
  return s;
}

RenderParams params_for(const Octree& tree, const Scene& s, uint32_t seed = 1) {
  RenderParams p;
  p.tree = tree.view();
  p.scene = s;
  p.seed = seed;
  p.coverage = tree.coverage.empty() ? nullptr : tree.coverage.data();
  return p;
}

// One path of the integrator along a given ray; returns its radiance.
Vec3 trace_path(const RenderParams& p, const Ray& ray, uint32_t pixel, uint32_t sample,
                uint32_t* scatter_events = nullptr) {
  PathState st;
  st.rng = Rng::for_sample(p.seed, pixel, sample);
  st.ray = ray;
  st.beta = Vec3(1.0f);
  st.radiance = Vec3(0.0f);
  st.bounce = 0;
  st.volume_bounces = 0;
  st.alive = true;
  while (st.alive) path_step(p, st);
  if (scatter_events) *scatter_events = st.volume_bounces;
  return st.radiance;
}

// The ray rounded to float, out of line: GCC 12's SLP vectoriser at -O2 (Debian 12.2) forwards the
// unrounded doubles of y and z to a later double(ray.d.y) when this is inlined beside it (seen
// here: 142662.77921194653 read back from a float), which would hand the oracle another ray.
__attribute__((noinline)) Ray rounded_to_float(const RayD& r) {
  return Ray{Vec3(float(r.o.x), float(r.o.y), float(r.o.z)),
             Vec3(float(r.d.x), float(r.d.y), float(r.d.z))};
}

// Sum over the oracle's leaves of the float64 chord length (world units) inside [0, inf).
double exact_chord_length(const LeafBoxes& boxes, const std::vector<uint32_t>& leaves,
                          const RayD& ray) {
  double len = 0.0;
  const double dl = length(ray.d);
  for (uint32_t leaf : leaves) {
    // Along an axis the ray is parallel to, the oracle decided the cell exactly (on a plane: the
    // cell above); the box's rounded double bounds must not decide it again.
    Vec3d lo = boxes.lo[leaf], hi = boxes.hi[leaf];
    for (int k = 0; k < 3; ++k)
      if (ray.d[k] == 0.0) {
        lo[k] = -INFINITY;
        hi[k] = INFINITY;
      }
    double t0, t1;
    if (slab(lo, hi, 0.0, ray.o, ray.d, 0.0, INFINITY, t0, t1)) len += (t1 - t0) * dl;
  }
  return len;
}

TEST(PhysicalMedium, PureAbsorberEqualsExpOfTheExactChordLength) {
  const float sigmas[] = {1e-3f, 0.1f, 1.0f, 10.0f, 100.0f, 1e4f};
  std::atomic<long> rays{0}, checked{0}, near_ties{0}, failures{0};
  double worst_rel = 0.0;
  std::string first_failure;
  std::mutex mu;
  for (size_t ci = 0; ci < cases().size(); ++ci) {
    const Case& c = cases()[ci];
    const ExactOracle oracle(c.tree);
    const LeafBoxes boxes = boxes_of(c.tree);
    const double bound_leaves = near_tie_bound_leaves(c.tree.header, 0.0);
    tbb::parallel_for(0, int(kdFamilyCount), [&](int fam) {
      RayMakerD maker{{c.tree, std::mt19937_64(4242 + 17 * fam + 1000 * ci)}};
      double local_worst = 0.0;
      for (int i = 0; i < 1300; ++i) {
        float tmin, tmax;
        const RayD rd = maker.make(fam, tmin, tmax);
        // The integrator's float ray, and the oracle on exactly its values.
        const Ray ray = rounded_to_float(rd);
        if (!(ray.d.x != 0.0f || ray.d.y != 0.0f || ray.d.z != 0.0f)) continue;
        const RayD exact_ray{Vec3d(ray.o), Vec3d(ray.d)};
        const ExactResult ex = oracle.run(exact_ray, 0.0, INFINITY);
        const double len = exact_chord_length(boxes, ex.leaves, exact_ray);
        ++rays;
        if (ex.near_tie) ++near_ties;
        for (float sigma : sigmas) {
          RenderParams p = params_for(c.tree, bare_physical_scene(sigma, 0.0f, 0.0f, 1.0f));
          const float got = trace_path(p, ray, 0, 0).x;
          p.aov = Aov::OpticalDepth;
          const double tau = double(render_aov(p, ray).x);
          const double tau_ref = double(sigma) * len;
          const double want = std::exp(-tau_ref);
          bool ok;
          if (!ex.near_tie) {
            ++checked;
            // Relative 1e-5, down to where float has no value (1e-37).
            ok = std::fabs(double(got) - want) <= 1e-5 * want + 1e-37 &&
                 std::fabs(tau - tau_ref) <= 1e-5 * std::max(1.0, tau_ref) + 1e-6 * tau_ref;
            if (want > 1e-30) local_worst = std::max(local_worst, std::fabs(got - want) / want);
          } else {
            // A near-tie: two crossings within E (r / |d_a| + r / |d_b|) in t of each other may
            // come in either order, so a leaf of at most that chord may be missed or added.
            double dmin = INFINITY;
            for (int k = 0; k < 3; ++k)
              if (exact_ray.d[k] != 0.0) dmin = std::min(dmin, std::fabs(exact_ray.d[k]));
            const double chord_bound =
                4.0 * bound_leaves * c.tree.header.resolution / dmin * length(exact_ray.d);
            ok = std::fabs(tau - tau_ref) <=
                 double(sigma) * chord_bound + 1e-6 * std::max(1.0, tau_ref);
          }
          if (!ok) {
            ++failures;
            std::lock_guard<std::mutex> lock(mu);
            if (first_failure.empty()) {
              char buf[400];
              std::snprintf(buf, sizeof buf,
                            "%s %s sigma %g: o=(%.9g %.9g %.9g) d=(%.9g %.9g %.9g) got T %.9g "
                            "tau %.12g, exact T %.9g tau %.12g",
                            c.name.c_str(), family_d_name(fam), sigma, ray.o.x, ray.o.y, ray.o.z,
                            ray.d.x, ray.d.y, ray.d.z, got, tau, want, tau_ref);
              first_failure = buf;
            }
          }
        }
      }
      std::lock_guard<std::mutex> lock(mu);
      worst_rel = std::max(worst_rel, local_worst);
    });
  }
  std::printf(
      "[absorber] %ld rays x 6 sigma_t, %ld checks at 1e-5, %ld near-ties, worst rel %.3g\n",
      rays.load(), checked.load(), near_ties.load(), worst_rel);
  EXPECT_GE(checked.load(), 100000);
  EXPECT_EQ(failures.load(), 0) << first_failure;
}

TEST(PhysicalMedium, WhiteFurnaceEverySampleIsOne) {
  // Albedo 1, sky 1, no ground, light or sphere: every path carries weight 1 until it escapes.
  const Case& bunny = cases()[1];  // bunny r = 0.1 solid
  const Octree& tree = bunny.tree;
  for (float g : {-0.9f, 0.0f, 0.9f}) {
    for (float thickness : {0.1f, 2.0f, 20.0f}) {  // optical thickness across the model (size 1)
      const RenderParams p = params_for(tree, bare_physical_scene(thickness, 1.0f, g, 1.0f));
      double sum = 0.0, worst = 0.0;
      long events = 0;
      const int n = 4000;
      std::mt19937_64 rng(99);
      RandomRays maker{tree, std::mt19937_64(7)};
      for (int i = 0; i < n; ++i) {
        const Vec3d o = maker.unit() * 2.0;
        const Ray ray{Vec3(o), Vec3(maker.root_point() - o)};
        uint32_t ev = 0;
        const Vec3 v = trace_path(p, ray, uint32_t(i), 0, &ev);
        events += ev;
        sum += v.x;
        worst = std::max(worst, std::fabs(double(v.x) - 1.0));
      }
      std::printf("[furnace] g %.1f thickness %4.1f: mean %.6f, worst |L - 1| %.2g, %.1f events\n",
                  g, thickness, sum / n, worst, double(events) / n);
      EXPECT_NEAR(sum / n, 1.0, 2e-3);
      EXPECT_LE(worst, 1e-6);
      if (thickness >= 20.0f) EXPECT_GT(events, n) << "the medium must actually scatter";
    }
  }
}

// Emission (docs/method.md, section 8). A pure absorber glowing with E gives E (1 - T) on every
// ray, T the exact transmittance of its chord (the optical-depth AOV); an "emissive furnace",
// sky E around a medium of any albedo glowing with E, is E everywhere (emission and in-scattering
// replace exactly what absorption and out-scattering take), in the mean of the paths.
TEST(PhysicalMedium, EmissionGlowsWhereTheMediumAbsorbs) {
  const Case& bunny = cases()[1];  // bunny r = 0.1 solid
  const Octree& tree = bunny.tree;
  const Vec3 glow(2.0f, 1.0f, 0.5f);
  RandomRays maker{tree, std::mt19937_64(11)};
  for (float sigma : {0.5f, 5.0f, 50.0f}) {
    Scene s = bare_physical_scene(sigma, 0.0f, 0.0f, 0.0f);
    s.emission = glow;
    RenderParams p = params_for(tree, s);
    double worst = 0.0;
    int inside = 0;
    for (int i = 0; i < 500; ++i) {
      const Vec3d o = maker.unit() * 2.0;
      const Ray ray{Vec3(o), Vec3(maker.root_point() - o)};
      p.aov = Aov::Beauty;
      const Vec3 got = trace_path(p, ray, uint32_t(i), 0);
      p.aov = Aov::OpticalDepth;
      const double t = std::exp(-double(render_aov(p, ray).x));
      inside += t < 1.0;
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, std::fabs(double(got[k]) - double(glow[k]) * (1.0 - t)));
    }
    EXPECT_LE(worst, 1e-5) << "sigma " << sigma;
    EXPECT_GT(inside, 50) << "the rays must cross the medium";
  }
  for (float albedo : {0.3f, 0.9f}) {
    Scene s = bare_physical_scene(20.0f, albedo, 0.6f, 1.0f);  // sky 1
    s.emission = Vec3(1.0f);
    const RenderParams p = params_for(tree, s);
    double sum = 0.0, sum2 = 0.0;
    const int n = 6000;
    for (int i = 0; i < n; ++i) {
      const Vec3d o = maker.unit() * 2.0;
      const Ray ray{Vec3(o), Vec3(maker.root_point() - o)};
      const double v = trace_path(p, ray, uint32_t(i), 1).x;
      sum += v;
      sum2 += v * v;
    }
    const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
    std::printf("[emissive furnace] albedo %.1f: mean %.5f +- %.5f\n", albedo, mean, sd);
    EXPECT_NEAR(mean, 1.0, 4.0 * sd + 1e-6) << "albedo " << albedo;
  }
  Scene off = bare_physical_scene(5.0f, 0.5f, 0.0f, 0.0f);  // no emission, no light, no sky
  const RenderParams p = params_for(tree, off);
  for (int i = 0; i < 200; ++i) {
    const Vec3d o = maker.unit() * 2.0;
    EXPECT_EQ(trace_path(p, Ray{Vec3(o), Vec3(maker.root_point() - o)}, uint32_t(i), 0).x, 0.0f);
  }
}

// One leaf (the box case at r = 1, depth 0): a point light, albedo 0.5, one scattering event.
TEST(PhysicalMedium, SingleScatteringInOneLeafMatchesQuadrature) {
  const Case& one = cases()[5];
  ASSERT_EQ(one.tree.header.leaf_count, 1u);
  const Octree& tree = one.tree;
  Vec3d lo, hi;
  tree.leaf_box(0, lo, hi);
  const float sigma = 1.5f, albedo = 0.5f;
  for (float g : {0.0f, 0.7f}) {
    Scene s = bare_physical_scene(sigma, albedo, g, 0.0f);
    s.light_intensity = Vec3(2.0f);
    s.light_radius = 0.0f;
    s.light_position = Vec3(float(hi.x) + 0.7f, float(hi.y) + 1.1f, float(lo.z) - 0.3f);
    s.max_volume_bounces = 1;
    const RenderParams p = params_for(tree, s, 5);
    const Vec3d L(s.light_position);
    auto chord = [&](const Vec3d& o, const Vec3d& d, double t0, double t1) {
      double a, b;
      return slab(lo, hi, 0.0, o, d, t0, t1, a, b) ? (b - a) * length(d) : 0.0;
    };
    const Vec3d centre = (lo + hi) * 0.5;
    const Vec3d eyes[] = {centre + Vec3d(0.1, 0.2, 3.0), centre + Vec3d(-2.5, 0.3, -0.4),
                          centre + Vec3d(0.05, -0.02, 0.1)};  // the last inside the leaf
    for (const Vec3d& eye : eyes) {
      const Vec3d dir = normalize(centre + Vec3d(0.13, -0.07, 0.02) - eye);
      // Quadrature: sigma_s T(0, t) p(cos) I / d^2 T(x, light), Simpson over the chord.
      double t0, t1;
      ASSERT_TRUE(slab(lo, hi, 0.0, eye, dir, 0.0, INFINITY, t0, t1));
      const int m = 20000;
      double integral = 0.0;
      for (int k = 0; k <= m; ++k) {
        const double t = t0 + (t1 - t0) * k / m;
        const Vec3d x = eye + dir * t;
        const Vec3d wi = L - x;
        const double d2 = dot(wi, wi);
        const double cos_t = dot(dir, wi) / std::sqrt(d2);
        const double ph = (1 - g * g) / (4 * M_PI * std::pow(1 + g * g - 2 * g * cos_t, 1.5));
        const double f = sigma * albedo * std::exp(-sigma * (t - t0)) * ph * 2.0 / d2 *
                         std::exp(-sigma * chord(x, wi, 0.0, 1.0));
        integral += f * (k == 0 || k == m ? 1 : (k % 2 ? 4 : 2));
      }
      integral *= (t1 - t0) / (3.0 * m);
      const Ray ray{Vec3(eye), Vec3(dir)};
      const int n = 400000;
      double sum = 0.0, sum2 = 0.0;
      for (int i = 0; i < n; ++i) {
        const double v = trace_path(p, ray, 3, uint32_t(i)).x;
        sum += v;
        sum2 += v * v;
      }
      const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
      std::printf("[single] g %.1f eye (%.2f %.2f %.2f): MC %.6g +- %.2g, quadrature %.6g\n", g,
                  eye.x, eye.y, eye.z, mean, se, integral);
      EXPECT_GT(integral, 0.0);
      EXPECT_NEAR(mean, integral, 3.0 * se);
      EXPECT_LT(se, 0.01 * integral) << "enough samples to mean something";
    }
  }
}

// Shadow rays' Russian roulette (Scene::shadow_roulette, render/medium.h): the mean of the
// estimate over many path streams equals the exact transmittance (roulette off) within 4 standard
// errors, at optical depths from under the bound to far past it, while the rays that lose stop
// early; off, the estimate is exactly the deterministic one.
TEST(PhysicalMedium, ShadowRouletteIsUnbiasedAndStopsEarly) {
  const Case& bunny = cases()[1];  // bunny r = 0.1 solid
  const Octree& tree = bunny.tree;
  const Vec3 x(-0.45f, 0.02f, 0.03f), y(0.48f, 0.05f, -0.02f);  // through the body
  for (float sigma : {0.5f, 2.0f, 4.0f, 8.0f, 30.0f}) {
    Scene s = bare_physical_scene(sigma, 0.9f, 0.0f, 0.0f);
    s.shadow_roulette = 0.0f;
    const RenderParams off = params_for(tree, s);
    const Rng path = Rng::for_sample(1, 2, 3);
    const double exact =
        shadow_transmittance_for<CloudModel::Physical, false>(off, x, y, ~0u, 0.0f, &path);
    s.shadow_roulette = 1.0f;  // a low bound, so most rays play
    const RenderParams on = params_for(tree, s);
    const int n = 400000;
    double sum = 0.0, sum2 = 0.0;
    long lost = 0;
    for (int i = 0; i < n; ++i) {
      const Rng r = Rng::for_sample(7, uint32_t(i), 11);
      const double v =
          shadow_transmittance_for<CloudModel::Physical, false>(on, x, y, ~0u, 0.0f, &r);
      sum += v;
      sum2 += v * v;
      lost += v == 0.0;
      if (i < 16) {  // with the roulette off the path's stream plays no part
        EXPECT_EQ(exact, (shadow_transmittance_for<CloudModel::Physical, false>(off, x, y, ~0u,
                                                                                0.0f, &r)));
      }
    }
    const double mean = sum / n, se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
    std::printf("[roulette] sigma %5.1f: exact %.6g, with roulette %.6g +- %.2g, %.1f%% lost\n",
                sigma, exact, mean, se, 100.0 * double(lost) / n);
    ASSERT_GT(exact, 0.0);
    // Survivors expected: n T / exp(-bound). Where that is under one (sigma 30: 1e-5), the
    // sample cannot show the mean; it must then be all zeros or rare survivors.
    const double survivors = n * exact / std::exp(-1.0);
    if (survivors > 100.0) {
      EXPECT_NEAR(mean, exact, 4.0 * se) << "sigma " << sigma;
    } else {
      EXPECT_LT(n - lost, 10) << "sigma " << sigma;
    }
    if (-std::log(exact) > 3.0) EXPECT_GT(lost, n / 2) << "deep rays mostly stop early";
  }
}

TEST(PhysicalMedium, HenyeyGreensteinSampling) {
  for (float g : {-0.9f, -0.3f, 0.0f, 0.5f, 0.85f, 0.99f}) {
    // The pdf over the sphere integrates to 1: 2 pi \int p(c) dc, Simpson in c = cos theta.
    const int m = 200000;
    double integral = 0.0;
    for (int k = 0; k <= m; ++k) {
      const double c = -1.0 + 2.0 * k / m;
      integral += double(hg_phase(float(c), g)) * (k == 0 || k == m ? 1 : (k % 2 ? 4 : 2));
    }
    integral *= 2.0 * M_PI * (2.0 / (3.0 * m));
    EXPECT_NEAR(integral, 1.0, 2e-4) << "g " << g;
    // Samples: mean cosine g; chi-square of 20 bins against the exact bin probabilities.
    const int n = 400000, bins = 20;
    std::vector<long> hist(bins, 0);
    Rng rng{12345u};
    double sum = 0.0, sum2 = 0.0;
    const Vec3 w = normalize(Vec3(0.3f, -0.5f, 0.8f));
    for (int i = 0; i < n; ++i) {
      const Vec3 d = sample_hg(w, g, rng);
      ASSERT_NEAR(length(d), 1.0f, 1e-5f);
      const double c = dot(d, w);
      sum += c;
      sum2 += c * c;
      hist[size_t(std::min(bins - 1, int((c + 1.0) * 0.5 * bins)))]++;
    }
    const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, g, 4.0 * se + 1e-4) << "g " << g;
    // Exact CDF of the cosine: P(C <= c) = (1 - g^2) / (2g) (1/sqrt(1 + g^2 - 2gc) - 1/(1 + g)).
    auto cdf = [&](double c) {
      if (std::fabs(g) < 1e-3) return (c + 1.0) * 0.5;
      return (1.0 - g * g) / (2.0 * g) *
             (1.0 / std::sqrt(1.0 + g * g - 2.0 * g * c) - 1.0 / (1.0 + g));
    };
    double chi2 = 0.0;
    int used = 0;
    for (int b = 0; b < bins; ++b) {
      const double pb = cdf(-1.0 + 2.0 * (b + 1) / bins) - cdf(-1.0 + 2.0 * b / bins);
      const double e = pb * n;
      if (e < 5.0) continue;
      chi2 += (hist[size_t(b)] - e) * (hist[size_t(b)] - e) / e;
      ++used;
    }
    // 99.9% quantile of chi-square with used - 1 <= 19 degrees of freedom: 43.8.
    EXPECT_LT(chi2, 43.8) << "g " << g << ", " << used << " bins";
  }
}

// The solid bunny's image-mean transmittance (physical, sigma_t fixed) barely moves with the
// resolution; the report model's (alpha per leaf) moves a lot.
TEST(PhysicalMedium, TransmittanceIsResolutionIndependent) {
  const Mesh bunny = load_mesh(asset("bunny.obj"));
  const double resolutions[] = {0.02, 0.01, 0.005};
  double phys[3], report[3];
  for (int k = 0; k < 3; ++k) {
    BuildOptions o;
    o.resolution = resolutions[k];
    o.fill = Fill::Solid;
    const Octree tree = build_octree(bunny, o);
    auto renderer = make_cpu_renderer();
    renderer->set_octree(tree);
    Camera cam;
    cam.eye = Vec3(0.0f, 0.1f, 2.4f);
    cam.target = Vec3(0.0f, 0.0f, 0.0f);
    FrameSettings f;
    f.width = 96;
    f.height = 72;
    f.jitter = false;
    f.aov = Aov::Transmittance;
    for (int model = 0; model < 2; ++model) {
      Scene s;
      s.model = model ? CloudModel::Physical : CloudModel::OpacityPerLeaf;
      s.sigma_t = 4.0f;
      s.alpha = 0.05f;
      renderer->set_frame(s, cam, f);
      renderer->render_pass(1);
      std::vector<float> rgb;
      renderer->film().read_mean(rgb);
      double sum = 0.0;
      for (size_t i = 0; i < rgb.size(); i += 3) sum += rgb[i];
      (model ? phys : report)[k] = sum / double(rgb.size() / 3);
    }
  }
  std::printf(
      "[resolution] mean T physical: %.5f %.5f %.5f (0.01 -> 0.005: %+.3f%%); report: "
      "%.5f %.5f %.5f (%+.3f%%)\n",
      phys[0], phys[1], phys[2], 100.0 * (phys[2] / phys[1] - 1.0), report[0], report[1], report[2],
      100.0 * (report[2] / report[1] - 1.0));
  EXPECT_LT(std::fabs(phys[2] / phys[1] - 1.0), 0.01);
}

TEST(PhysicalMedium, NoNanOrInfAcrossSigmaAndGrazingRays) {
  const Case& c = cases()[0];  // bunny r = 0.05 shell
  for (float sigma : {1e-6f, 1e-2f, 1.0f, 1e2f, 1e4f, 1e6f}) {
    Scene s = bare_physical_scene(sigma, 0.8f, 0.6f, 1.0f);
    s.ground = true;
    s.ground_y = float(c.tree.header.root_min.y) + 0.2f;
    s.light_intensity = Vec3(10.0f);
    s.max_volume_bounces = 256;
    const RenderParams p = params_for(c.tree, s);
    RayMakerD maker{{c.tree, std::mt19937_64(5)}};
    for (int fam = 0; fam < kdFamilyCount; ++fam)
      for (int i = 0; i < 200; ++i) {
        float tmin, tmax;
        const RayD rd = maker.make(fam, tmin, tmax);
        const Ray ray{Vec3(rd.o), Vec3(rd.d)};
        const Vec3 v = trace_path(p, ray, uint32_t(i), uint32_t(fam));
        ASSERT_TRUE(finite_f(v.x) && finite_f(v.y) && finite_f(v.z) && v.x >= 0.0f)
            << "sigma " << sigma << " " << family_d_name(fam) << " -> " << v.x;
      }
    // Grazing the ground: rays along it from inside the medium.
    const Ray graze{Vec3(0.0f, s.ground_y + 1e-6f, 0.0f), Vec3(1.0f, 1e-7f, 0.3f)};
    const Vec3 v = trace_path(p, graze, 1, 1);
    EXPECT_TRUE(finite_f(v.x) && v.x >= 0.0f);
  }
}

// A free flight through a leaf of zero extinction never collides, even for a target optical depth
// of exactly 0 (u = 0); through a full leaf that target collides at the entry.
TEST(PhysicalMedium, FreeFlightThroughAnEmptyLeaf) {
  const Case& one = cases()[5];  // one leaf
  const Ray ray{Vec3(-3.0f, 0.01f, 0.02f), Vec3(1.0f, 0.0f, 0.0f)};
  for (uint8_t q : {uint8_t(0), uint8_t(255)}) {
    const uint8_t cov[1] = {q};
    MediumVisitor v{RayChords(one.tree.header, ray),
                    LeafExtinction{5.0f, cov},
                    0.0,
                    INFINITY,
                    true,
                    FlightWalk{0.0},
                    DepthWalk{0.0}};  // a free flight
    traverse(one.tree.view(), ray, 0.0f, INFINITY, v);
    if (q == 0) {
      EXPECT_EQ(v.flight_walk.t_hit, -1.0);
    } else {
      Vec3d lo, hi;
      one.tree.leaf_box(0, lo, hi);
      EXPECT_DOUBLE_EQ(v.flight_walk.t_hit, lo.x + 3.0);
    }
  }
}

TEST(PhysicalMedium, CoverageScalesEachLeafsExtinction) {
  const uint8_t cov[3] = {0, 128, 255};
  const LeafExtinction e{8.0f, cov};
  EXPECT_EQ(e(0), 0.0);
  EXPECT_DOUBLE_EQ(e(1), 8.0 * 128.0 / 255.0);
  EXPECT_DOUBLE_EQ(e(2), 8.0);
  const LeafExtinction u{8.0f, nullptr};
  EXPECT_DOUBLE_EQ(u(1), 8.0);
  // A renderer asked for coverage density without an octree built with coverage says so.
  const Case& c = cases()[0];
  ASSERT_TRUE(c.tree.coverage.empty());
  auto r = make_cpu_renderer();
  r->set_octree(c.tree);
  Scene s;
  s.model = CloudModel::Physical;
  s.density = Density::Coverage;
  r->set_frame(s, Camera{}, FrameSettings{});
  EXPECT_THROW(r->render_pass(1), Error);
}

}  // namespace
}  // namespace oc
