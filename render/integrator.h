// The per-sample path tracer, written once for the CPU and the CUDA backend (docs/method.md,
// sections 3, 4 and 7): front-to-back compositing of the octree's leaves
// (equations 5-9) or the physical medium (render/medium.h), a
// Lambertian ground, an optional glass or mirror sphere, a point light sampled on its sphere,
// a constant sky, at most max_bounces bounces with Russian roulette, and the transmittance
// threshold. No recursion and no virtual calls.
#pragma once

#include <cstdint>

#include "base/exact_math.h"
#include "base/hostdev.h"
#include "base/rng.h"
#include "octree/traversal.h"
#include "render/camera.h"
#include "render/light_points.h"
#include "render/medium.h"
#include "render/scene.h"

namespace oc {

// All a sample needs; pointers are host memory on the CPU backend, device memory on CUDA.
struct RenderParams {
  OctreeView tree;
  const float* light_cache = nullptr;  // per leaf: mean transmittance to the light (or null)
  const uint8_t* coverage = nullptr;   // per leaf: q / 255 inside the solid (Density::Coverage)
  // Per leaf: a volume model's density (octree/build_grid.h), or null (a mesh). It scales the
  // physical medium's sigma_t (whatever Scene::density says) and turns the opacity model's alpha
  // into 1 - (1 - alpha)^density (docs/method.md, section 1b).
  const float* density = nullptr;
  // Per leaf, 8 corner densities of a linearly interpolated volume (Octree::density_corners), or
  // null: the physical medium then blends them trilinearly inside each leaf (render/medium.h);
  // the opacity model and the light cache read the leaf's mean (density).
  const float* density_corners = nullptr;
  Scene scene;
  CameraFrame camera;
  uint32_t seed = 1;
  bool jitter = true;
  Aov aov = Aov::Beauty;
  // The film's first pixel in the whole image (row_begin * width: a band of rows, `--tile`) and
  // the sequence index of its first sample (`--spp-range`): film pixel p is image pixel
  // p + pixel_offset, a pass's sample n is sample sample_offset + n of the sequence.
  uint32_t pixel_offset = 0;
  uint32_t sample_offset = 0;
};

constexpr float kPi = 3.14159265358979323846f;
constexpr float kRayEpsilon = 1e-4f;  // offset of secondary rays from surfaces, world units

OC_HD OC_INLINE Vec3 leaf_center(const OctreeHeader& h, const uint32_t cell[3]) {
  const float r = float(h.resolution);
  return Vec3(float(h.root_min.x) + (float(cell[0]) + 0.5f) * r,
              float(h.root_min.y) + (float(cell[1]) + 0.5f) * r,
              float(h.root_min.z) + (float(cell[2]) + 0.5f) * r);
}

// Uniform point on the light's sphere (the first uniform gives z, the second the azimuth).
OC_HD OC_INLINE Vec3 sample_light(const Scene& s, Rng& rng) {
  const float u1 = rng.uniform();
  const float u2 = rng.uniform();
  return sphere_point(s.light_position, s.light_radius, u1, u2);
}

// Ray-sphere: nearest t in (tmin, tmax) or -1.
OC_HD OC_INLINE float hit_sphere(const Scene& s, const Ray& ray, float tmin, float tmax) {
  const Vec3 oc = ray.o - s.sphere_center;
  const float a = dot(ray.d, ray.d);
  const float b = dot(oc, ray.d);
  const float c = dot(oc, oc) - s.sphere_radius * s.sphere_radius;
  const float disc = b * b - a * c;
  if (disc < 0.0f) return -1.0f;
  const float sq = sqrtf(disc);
  float t = (-b - sq) / a;
  if (t <= tmin || t >= tmax) t = (-b + sq) / a;
  return (t > tmin && t < tmax) ? t : -1.0f;
}

// A volume model's leaf in the opacity model keeps (1 - alpha)^density of the light
// (exp2(density log2(1 - alpha)); alpha 1 gives log2 0 = -inf and so 0). A mesh's leaf keeps
// 1 - alpha, computed by the callers as before.
OC_HD OC_INLINE float volume_one_minus_alpha(float one_minus_alpha, float density) {
  return exp2f(density * log2f(one_minus_alpha));
}

// Counts leaves along a ray; stops early once (1 - alpha)^n falls under the threshold.
struct TransmittanceVisitor {
  float one_minus_alpha;
  float threshold;
  uint32_t skip_leaf;              // the leaf a shadow ray starts in (not counted), or ~0u
  const float* density = nullptr;  // a volume model's (RenderParams::density), or null
  float transmittance = 1.0f;
  OC_HD bool operator()(uint32_t leaf, float, float, const uint32_t*) {
    if (leaf == skip_leaf) return true;
    transmittance *=
        density ? volume_one_minus_alpha(one_minus_alpha, density[leaf]) : one_minus_alpha;
    if (transmittance < threshold) {
      transmittance = 0.0f;
      return false;
    }
    return true;
  }
};

// G (every function below with it): whether the octree has a volume model's densities
// (RenderParams::density). It is a template parameter, chosen per kernel (render/kernels.h), so
// that a mesh's kernels carry no density pointer in their visitors: with the pointer read at run
// time the bundled cloud lost 3.5% and the bunny 2% at 1080p (H200, same call; BENCHMARKS.md).
template <bool G>
OC_HD OC_INLINE LeafExtinction leaf_extinction(const RenderParams& p) {
  return LeafExtinction{p.scene.sigma_t,
                        p.scene.density == Density::Coverage ? p.coverage : nullptr,
                        G ? p.density : nullptr, G ? p.density_corners : nullptr};
}

// Transmittance from point x to point y through the cloud (and 0 if the sphere or the ground
// blocks the segment).
// OC_SHADOW_TRAVERSAL_NOINLINE (defined only by one diagnostic variant of the GPU tests,
// tests/gpu/gpu_tests.cmake) keeps the shadow traversal out of line, so that it no longer nests
// inside the primary traversal's inlined loop.
#if defined(OC_SHADOW_TRAVERSAL_NOINLINE) && defined(__CUDACC__)
#define OC_SHADOW_LINKAGE static __noinline__
#else
#define OC_SHADOW_LINKAGE inline
#endif
// The cloud's model is a template parameter (one compiled path per model, so the opacity model's
// kernel carries none of the physical medium's registers); the functions without it dispatch on
// p.scene.model.
// cutoff (the opacity model only): a transmittance under it counts as 0, as under the scene's
// threshold, so that the traversal stops there (the light cache's, render/light_cache_method.h).
// path_rng (the physical medium only): the path's random stream, from which a shadow ray's
// Russian roulette (Scene::shadow_roulette, render/medium.h) seeds a stream of its own without
// advancing it; null: no roulette.
// The physical medium's traversals call the ray set-up out of line (octree/traversal.h,
// OutlineSetup: its kernel holds several traversals and runs faster so, measured on an H100);
// the opacity model's inline it.
constexpr bool kOutlinePhysicalSetup = true;

// Whether the sphere or the ground blocks the segment from x to y (a shadow ray's transmittance
// is then 0, with no traversal).
OC_HD OC_INLINE bool shadow_blocked(const Scene& s, const Vec3& x, const Vec3& y) {
  if (s.sphere && hit_sphere(s, Ray{x, y - x}, kRayEpsilon, 1.0f) > 0.0f) return true;
  return s.ground && ((x.y - s.ground_y) * (y.y - s.ground_y) < 0.0f);
}

// A physical shadow ray's optical-depth walk: the threshold's cutoff, and the roulette seeded from
// the path's stream (without advancing it) when path_rng is given and the scene has it on.
OC_HD OC_INLINE DepthWalk shadow_walk(const Scene& s, const Rng* path_rng) {
  DepthWalk w{tau_cutoff(s.threshold)};
  if (path_rng && s.shadow_roulette > 0.0f) {
    w.roulette_tau = double(s.shadow_roulette);
    w.roulette = Rng{pcg_hash(path_rng->state ^ 0x68e31da4u)};
  }
  return w;
}

template <CloudModel M, bool G>
OC_HD OC_SHADOW_LINKAGE float shadow_transmittance_for(const RenderParams& p, const Vec3& x,
                                                       const Vec3& y, uint32_t skip_leaf,
                                                       float cutoff = 0.0f,
                                                       const Rng* path_rng = nullptr) {
  const Scene& s = p.scene;
  const Ray ray{x, y - x};
  if (shadow_blocked(s, x, y)) return 0.0f;
  if constexpr (M == CloudModel::Physical) {
    OpticalDepthVisitor v{RayChords(p.tree.header, ray), leaf_extinction<G>(p), 0.0, 1.0,
                          shadow_walk(s, path_rng)};
    traverse<Ray, OpticalDepthVisitor, kOutlinePhysicalSetup>(p.tree, ray, 0.0f, 1.0f, v);
    return v.transmittance();
  } else {
    TransmittanceVisitor v{1.0f - s.alpha, fmaxf(s.threshold, cutoff), skip_leaf,
                           G ? p.density : nullptr};
    traverse(p.tree, ray, 0.0f, 1.0f, v);
    return v.transmittance;
  }
}

OC_HD inline float shadow_transmittance(const RenderParams& p, const Vec3& x, const Vec3& y,
                                        uint32_t skip_leaf) {
  if (p.density)
    return p.scene.model == CloudModel::Physical
               ? shadow_transmittance_for<CloudModel::Physical, true>(p, x, y, skip_leaf)
               : shadow_transmittance_for<CloudModel::OpacityPerLeaf, true>(p, x, y, skip_leaf);
  return p.scene.model == CloudModel::Physical
             ? shadow_transmittance_for<CloudModel::Physical, false>(p, x, y, skip_leaf)
             : shadow_transmittance_for<CloudModel::OpacityPerLeaf, false>(p, x, y, skip_leaf);
}

// Where the opacity model's leaves get their light from: read at run time (RenderParams::
// light_cache, null: a shadow ray a leaf), or fixed at compile time, so that the light cache's
// kernels carry none of the registers of the shadow ray nested in each leaf's visit
// (render/kernels.h picks the kernel by whether the cache is there, RenderParams::light_cache).
enum class LeafLight { Runtime, Cache, ShadowRays };

// Front-to-back compositing of voxels lit by the point light (equations 7 and 8), or, with
// shadow set, only the transmittance of a surface's shadow ray through them (what
// TransmittanceVisitor gives from the same products): one visitor, so that the opacity model's
// path traces both through one traversal call site (path_step_for), as the physical medium does.
template <bool G, LeafLight L = LeafLight::Runtime>
struct CompositeVisitorFor {
  const RenderParams* p;
  Rng* rng;
  bool shadow = false;              // a shadow ray: no light gathered, no draws
  Vec3 radiance{0.0f, 0.0f, 0.0f};  // composited colour, before the path throughput
  float transmittance = 1.0f;
  bool absorbed = false;  // stopped by the threshold
  OC_HD bool operator()(uint32_t leaf, float, float, const uint32_t* cell) {
    const Scene& s = p->scene;
    // What the leaf lets through: 1 - alpha, or a volume model's (1 - alpha)^density.
    float keep;
    if constexpr (G)
      keep = volume_one_minus_alpha(1.0f - s.alpha, p->density[leaf]);
    else
      keep = 1.0f - s.alpha;
    if (!shadow) {
      // Light reaching the voxel's centre: transmittance times fall-off, T / d^2 (equation 8),
      // from the per-leaf cache or from one shadow ray to a point sampled on the light's sphere.
      float arrival;
      const bool cached =
          L == LeafLight::Runtime ? p->light_cache != nullptr : L == LeafLight::Cache;
      if (cached) {
        arrival = p->light_cache[leaf];
      } else {
        const Vec3 x = leaf_center(p->tree.header, cell);
        const Vec3 y = sample_light(s, *rng);
        const Vec3 to_light = y - x;
        arrival = shadow_transmittance_for<CloudModel::OpacityPerLeaf, G>(*p, x, y, leaf) /
                  dot(to_light, to_light);
      }
      const Vec3 c = s.cloud_albedo * s.light_intensity * arrival;
      radiance += c * (transmittance * (G ? 1.0f - keep : s.alpha));
    }
    transmittance *= keep;
    if (transmittance < s.threshold) {
      transmittance = 0.0f;
      absorbed = true;
      return false;
    }
    return true;
  }
};

using CompositeVisitor = CompositeVisitorFor<false>;  // a mesh's leaves

struct CountVisitor {
  float count = 0.0f;
  OC_HD bool operator()(uint32_t, float, float, const uint32_t*) {
    count += 1.0f;
    return true;
  }
};

OC_HD OC_INLINE Vec3 reflect(Vec3 d, Vec3 n) {
  return d - n * (2.0f * dot(d, n));
}

// Exact unpolarised Fresnel reflectance for a dielectric; cos_i > 0, eta = n_i / n_t.
OC_HD OC_INLINE float fresnel_dielectric(float cos_i, float eta, float& cos_t) {
  const float sin_t2 = eta * eta * fmaxf(0.0f, 1.0f - cos_i * cos_i);
  if (sin_t2 >= 1.0f) {
    cos_t = 0.0f;
    return 1.0f;
  }
  cos_t = sqrtf(1.0f - sin_t2);
  const float rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const float rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5f * (rs * rs + rp * rp);
}

// Cosine-weighted direction around normal n.
OC_HD OC_INLINE Vec3 sample_cosine(Vec3 n, Rng& rng) {
  const float u1 = rng.uniform(), u2 = rng.uniform();
  const float r = sqrtf(u1);
  float sin_phi, cos_phi;
  sincos_turns(u2, sin_phi, cos_phi);  // azimuth 2 pi u2
  const float lx = r * cos_phi, ly = r * sin_phi, lz = sqrtf(fmaxf(0.0f, 1.0f - u1));
  const Vec3 a = fabsf(n.x) > 0.9f ? Vec3(0.0f, 1.0f, 0.0f) : Vec3(1.0f, 0.0f, 0.0f);
  const Vec3 t = normalize(cross(a, n));
  const Vec3 b = cross(n, t);
  return t * lx + b * ly + n * lz;
}

// What a physical path does after its pending shadow ray (PathState::pending).
constexpr uint8_t kShadowNone = 0, kShadowCollision = 1, kShadowGround = 2;

// A path in flight: what one step of the path tracer reads and writes (one traversal: a path's
// ray or its pending shadow ray). The megakernel runs a path's steps in a loop
// (render_sample), the regenerating kernel the steps of one path after another
// (render/cuda/regenerate.cuh); the wavefront backend variant stores paths between step kernels
// and compacts the live ones (render/cuda/wavefront.cuh).
struct PathState {
  Ray ray;
  Vec3 beta;      // path throughput
  Vec3 radiance;  // radiance gathered so far
  Rng rng;
  uint32_t bounce;          // surface interactions so far
  uint32_t volume_bounces;  // scattering events in the physical medium so far
  bool alive;
  // path_step_for runs one traversal a call: the shadow ray to trace next, from shadow_from to
  // shadow_to, and what the path does after it (kShadow*; the opacity model's only kShadowGround).
  uint8_t pending = kShadowNone;
  Vec3 shadow_from, shadow_to;
  Vec3 after;  // after a collision: the unit direction w before it; at the ground: the normal
  // The light's factor but the transmittance, as a ratio: hg / d^2 after a collision, cos /
  // (pi d^2) at the ground (kept apart so the product rounds as (T a) / b, as it always did).
  float nee_a, nee_b;
};

OC_HD OC_INLINE PathState path_begin(const RenderParams& p, int i, int j, uint32_t sample) {
  const uint32_t pixel = uint32_t(j) * uint32_t(p.camera.width) + uint32_t(i);
  PathState st;
  st.rng = Rng::for_sample(p.seed, pixel, sample);
  float jx = 0.5f, jy = 0.5f;
  if (p.jitter) {
    jx = st.rng.uniform();
    jy = st.rng.uniform();
  }
  st.ray = camera_ray(p.camera, i, j, jx, jy);
  st.beta = Vec3(1.0f);
  st.radiance = Vec3(0.0f);
  st.bounce = 0;
  st.volume_bounces = 0;
  st.alive = true;
  st.pending = kShadowNone;
  return st;
}

// The physical medium's path, one traversal a call (render/medium.h): either the path's ray to the
// nearest surface (a free flight, or the exact transmittance where the medium only absorbs) or
// the pending shadow ray of its last collision or ground hit, both through the one traversal call
// site below, so that the lanes of a warp tracing either step through the same loop together
// (issue 20). The random draws, their order and every value are those of a whole bounce in one
// call (the shadow ray's roulette draws from a stream of its own), so the images are the same.
// Clears st.alive when the path ends.

// The continuation after a collision's next-event estimation: the event count, the next
// direction from the phase function, and the Russian roulette from the fourth event on.
OC_HD OC_INLINE void after_collision(const Scene& s, PathState& st) {
  if (++st.volume_bounces >= s.max_volume_bounces) return;
  st.ray = Ray{st.shadow_from, sample_hg(st.after, s.g, st.rng)};
  // Russian roulette from the fourth scattering event on: survive with probability max(beta).
  if (st.volume_bounces >= 4) {
    const float q = fminf(1.0f, max_component(st.beta));
    if (q < 1.0f) {
      if (!(st.rng.uniform() < q)) return;
      st.beta = st.beta * (1.0f / q);
    }
  }
  st.alive = true;
}

// The continuation at a surface after its direct light (the ground's shadow ray, or none): the
// next ray from the ground (st.shadow_from, normal st.after) or the sphere (hit at x), and the
// Russian roulette from the third bounce on. bounce: surface interactions before this one.
OC_HD OC_INLINE void after_surface(const Scene& s, PathState& st, int surface, const Vec3& x,
                                   uint32_t bounce) {
  if (bounce + 1 >= s.max_bounces) return;  // the last still gathered direct light
  Ray& ray = st.ray;
  Vec3& beta = st.beta;
  if (surface == 1) {  // from the ground: st.shadow_from (x lifted by kRayEpsilon), normal st.after
    const Vec3 n = st.after;
    beta *= s.ground_albedo;
    ray = Ray{st.shadow_from, sample_cosine(n, st.rng)};
  } else {
    Vec3 n = (x - s.sphere_center) * (1.0f / s.sphere_radius);
    const Vec3 d = normalize(ray.d);
    beta *= s.sphere_tint;
    if (s.sphere_material == SphereMaterial::Mirror) {
      ray = Ray{x + n * kRayEpsilon, reflect(d, n)};
    } else {
      float cos_i = -dot(d, n);
      float eta = 1.0f / s.sphere_ior;
      if (cos_i < 0.0f) {  // leaving the glass
        n = -n;
        cos_i = -cos_i;
        eta = s.sphere_ior;
      }
      float cos_t;
      const float f = fresnel_dielectric(cos_i, eta, cos_t);
      if (st.rng.uniform() < f) {
        ray = Ray{x + n * kRayEpsilon, reflect(d, n)};
      } else {
        const Vec3 t = d * eta + n * (eta * cos_i - cos_t);
        ray = Ray{x - n * kRayEpsilon, t};
      }
    }
  }
  // Russian roulette from the third bounce on.
  if (bounce >= 2) {
    const float q = fminf(0.95f, max_component(beta));
    if (!(st.rng.uniform() < q)) return;
    beta = beta * (1.0f / q);
  }
  st.alive = true;
}

// The nearest surface along a path's ray: its t (world t of the ray, infinity if none) and
// which it is, 0 none, 1 the ground, 2 the sphere.
OC_HD OC_INLINE int nearest_surface(const Scene& s, const Ray& ray, float& t_surface) {
  t_surface = oc_inf();
  int surface = 0;
  if (s.ground && ray.d.y != 0.0f) {
    const float t = (s.ground_y - ray.o.y) / ray.d.y;
    if (t > kRayEpsilon) {
      t_surface = t;
      surface = 1;
    }
  }
  if (s.sphere) {
    const float t = hit_sphere(s, ray, kRayEpsilon, t_surface);
    if (t > 0.0f) {
      t_surface = t;
      surface = 2;
    }
  }
  return surface;
}

// At the ground hit x of ray: the normal (st.after), the lifted start of what follows
// (st.shadow_from), and the direct light's sample. Returns true with its shadow ray pending
// (shadow_to, nee_a = cos / nee_b = pi d^2) where the light is above the ground's lit side and
// neither the sphere nor the ground blocks it; false: no direct light (after_surface next).
OC_HD OC_INLINE bool ground_light(const Scene& s, const Ray& ray, const Vec3& x, PathState& st) {
  const Vec3 n(0.0f, ray.o.y > s.ground_y ? 1.0f : -1.0f, 0.0f);
  st.after = n;
  st.shadow_from = x + n * kRayEpsilon;
  const Vec3 y = sample_light(s, st.rng);
  const Vec3 wi = y - x;
  const float d2 = dot(wi, wi);
  const float cos_l = dot(n, wi) * (1.0f / sqrtf(d2));
  if (!(cos_l > 0.0f) || shadow_blocked(s, st.shadow_from, y)) return false;
  st.shadow_to = y;
  st.nee_a = cos_l;
  st.nee_b = kPi * d2;
  st.pending = kShadowGround;
  return true;
}

// The ground's direct light once its shadow ray's transmittance tr is known.
OC_HD OC_INLINE void add_ground_light(const Scene& s, PathState& st, float tr) {
  st.radiance += st.beta * s.ground_albedo * s.light_intensity * (tr * st.nee_a / st.nee_b);
}

// The path's ray reached the sky (surface 0) or a surface (1 the ground, 2 the sphere, at world
// t_surface of ray), its weight already in st.beta: the sky's light, or the surface's direct
// light and next ray (after_surface, which sets st.alive to go on). Returns true when the ground's
// shadow ray is pending instead (ground_light): its answer, then after_surface, come next.
OC_HD OC_INLINE bool reach_surface(const Scene& s, PathState& st, const Ray& ray, int surface,
                                   float t_surface) {
  const uint32_t bounce = st.bounce;
  st.bounce = bounce + 1;
  if (surface == 0) {
    st.radiance += st.beta * s.sky;
    return false;
  }
  const Vec3 x = ray.o + ray.d * t_surface;
  if (surface == 1 && ground_light(s, ray, x, st)) return true;  // direct light through the cloud
  after_surface(s, st, surface, x, bounce);
  return false;
}

template <bool G>
OC_HD inline void physical_path_step(const RenderParams& p, PathState& st) {
  const Scene& s = p.scene;
  const uint8_t pending = st.pending;
  st.alive = false;
  st.pending = kShadowNone;
  // The ray of this step, and its visitor.
  const bool absorb_only = !(max_component(s.cloud_albedo) > 0.0f);  // nothing scatters
  // (The nearest surface and the surface's step are written out here rather than through
  // nearest_surface and reach_surface, as the opacity model's path has them: the same values, but
  // with the helpers this kernel ran 9% slower on an H200, nvcc 13.0; BENCHMARKS.md, session 17.)
  float t_surface = oc_inf();
  int surface = 0;  // 0 none, 1 ground, 2 sphere
  Ray ray = st.ray;
  if (pending != kShadowNone) {
    ray = Ray{st.shadow_from, st.shadow_to - st.shadow_from};
    t_surface = 1.0f;
  } else {
    if (s.ground && ray.d.y != 0.0f) {
      const float t = (s.ground_y - ray.o.y) / ray.d.y;
      if (t > kRayEpsilon) {
        t_surface = t;
        surface = 1;
      }
    }
    if (s.sphere) {
      const float t = hit_sphere(s, ray, kRayEpsilon, t_surface);
      if (t > 0.0f) {
        t_surface = t;
        surface = 2;
      }
    }
  }
  const bool flight = pending == kShadowNone && !absorb_only;
  MediumVisitor v{RayChords(p.tree.header, ray),
                  leaf_extinction<G>(p),
                  0.0,
                  double(t_surface),
                  flight,
                  FlightWalk{0.0},
                  DepthWalk{tau_cutoff(s.threshold)}};
  // The walks' draws are set after the aggregate (nvcc 13.0's front end crashed on a conditional
  // of two class prvalues inside it).
  if (flight) v.flight_walk.target = sample_optical_depth(st.rng);
  if (pending != kShadowNone) v.depth_walk = shadow_walk(s, &st.rng);
  traverse<Ray, MediumVisitor, kOutlinePhysicalSetup>(p.tree, ray, 0.0f, t_surface, v);

  if (pending != kShadowNone) {  // the shadow ray's answer, then what follows it
    const float tr = v.depth_walk.transmittance();
    if (pending == kShadowCollision) {
      if (tr > 0.0f && st.nee_b > 0.0f)
        st.radiance += st.beta * s.light_intensity * (tr * st.nee_a / st.nee_b);
      after_collision(s, st);
    } else {
      st.radiance += st.beta * s.ground_albedo * s.light_intensity * (tr * st.nee_a / st.nee_b);
      after_surface(s, st, 1, st.shadow_from, st.bounce - 1);
    }
    return;
  }
  if (absorb_only) {
    const float tr =
        v.depth_walk.tau < v.depth_walk.tau_stop ? transmittance_of(v.depth_walk.tau) : 0.0f;
    // Emission sigma_a E along the chord, all absorbed: E (1 - T) (docs/method.md, section 8).
    if (max_component(s.emission) > 0.0f) st.radiance += st.beta * s.emission * (1.0f - tr);
    if (!(tr > 0.0f)) return;
    st.beta *= tr;
  } else if (v.flight_walk.t_hit >= 0.0) {
    // A collision at x: it scatters with probability albedo = sigma_s / sigma_t, carried as a
    // weight.
    const Vec3 x = st.ray.o + st.ray.d * float(v.flight_walk.t_hit);
    const Vec3 w = normalize(st.ray.d);
    // Emission at the collision: it absorbs with probability 1 - albedo, and then gives E.
    if (max_component(s.emission) > 0.0f)
      st.radiance += st.beta * (Vec3(1.0f) - s.cloud_albedo) * s.emission;
    st.beta *= s.cloud_albedo;
    st.shadow_from = x;
    st.after = w;
    if (max_component(s.light_intensity) > 0.0f) {
      // In-scattered light: I p(w . wi) T / d^2 (the point light's radiant intensity over d^2),
      // T from the shadow ray traced next.
      const Vec3 y = sample_light(s, st.rng);
      const Vec3 wi = y - x;
      const float d2 = dot(wi, wi);
      if (!shadow_blocked(s, x, y)) {
        st.shadow_to = y;
        st.nee_a = hg_phase(dot(w, wi) * (1.0f / sqrtf(d2)), s.g);
        st.nee_b = d2;
        st.pending = kShadowCollision;
        st.alive = true;
        return;
      }
    }
    after_collision(s, st);
    return;
  }
  // The ray reached the surface or the sky, its weight already in st.beta.
  const uint32_t bounce = st.bounce;
  st.bounce = bounce + 1;
  if (surface == 0) {
    st.radiance += st.beta * s.sky;
    return;
  }
  const Vec3 x = ray.o + ray.d * t_surface;
  if (surface == 1) {
    const Vec3 n(0.0f, ray.o.y > s.ground_y ? 1.0f : -1.0f, 0.0f);
    st.after = n;
    st.shadow_from = x + n * kRayEpsilon;
    // Direct light through the cloud, from the shadow ray traced next.
    const Vec3 y = sample_light(s, st.rng);
    const Vec3 wi = y - x;
    const float d2 = dot(wi, wi);
    const float cos_l = dot(n, wi) * (1.0f / sqrtf(d2));
    if (cos_l > 0.0f) {
      if (!shadow_blocked(s, st.shadow_from, y)) {
        st.shadow_to = y;
        st.nee_a = cos_l;
        st.nee_b = kPi * d2;
        st.pending = kShadowGround;
        st.alive = true;
        return;
      }
    }
  }
  after_surface(s, st, surface, x, bounce);
}

// The opacity model's path, one traversal a call: the cloud in front of the nearest surface
// (compositing), then the surface's direct light or the sky; a ground hit's shadow ray is traced
// by the next call, through the same call site (the visitor in shadow mode), so that a warp's
// lanes in either step through one loop (as the physical medium's, issue 19). The draws and every
// value are those of a whole bounce in one call. Clears st.alive when the path ends.
template <bool G, LeafLight L>
OC_HD inline void opacity_path_step(const RenderParams& p, PathState& st) {
  const Scene& s = p.scene;
  const bool shadow = st.pending != kShadowNone;
  st.alive = false;
  st.pending = kShadowNone;
  float t_surface = 1.0f;  // a shadow ray's end
  int surface = 0;         // 0 none, 1 ground, 2 sphere
  Ray ray = st.ray;
  if (shadow)
    ray = Ray{st.shadow_from, st.shadow_to - st.shadow_from};
  else
    surface = nearest_surface(s, ray, t_surface);
  CompositeVisitorFor<G, L> cv{&p, &st.rng, shadow};
  traverse(p.tree, ray, 0.0f, t_surface, cv);
  if (!shadow) {
    st.radiance += st.beta * cv.radiance;
    if (cv.absorbed) return;
    st.beta *= cv.transmittance;
    // The sky or a surface. The ground's shadow ray: on the GPU by the next call; on the host,
    // where no warp waits on it, at once (the same values, 1.8% faster on the CPU).
    if (!reach_surface(s, st, ray, surface, t_surface)) return;
#if OC_ON_DEVICE
    st.alive = true;
    return;
#else
    st.pending = kShadowNone;
    cv = CompositeVisitorFor<G, L>{&p, &st.rng, true};
    traverse(p.tree, Ray{st.shadow_from, st.shadow_to - st.shadow_from}, 0.0f, 1.0f, cv);
#endif
  }
  // The ground's shadow ray's answer, then the next ray from the ground.
  add_ground_light(s, st, cv.transmittance);
  after_surface(s, st, 1, st.shadow_from, st.bounce - 1);
}

// One traversal of a path of model M (opacity_path_step, physical_path_step; L: the opacity
// model's leaf light). Clears st.alive when the path ends.
template <CloudModel M, bool G, LeafLight L = LeafLight::Runtime>
OC_HD inline void path_step_for(const RenderParams& p, PathState& st) {
  if constexpr (M == CloudModel::Physical) {
    physical_path_step<G>(p, st);
  } else {
    opacity_path_step<G, L>(p, st);
  }
}

template <bool G>
OC_HD inline void path_step_with(const RenderParams& p, PathState& st) {
  if (p.scene.model == CloudModel::Physical)
    path_step_for<CloudModel::Physical, G>(p, st);
  else
    path_step_for<CloudModel::OpacityPerLeaf, G>(p, st);
}

OC_HD inline void path_step(const RenderParams& p, PathState& st) {
  if (p.density)
    path_step_with<true>(p, st);
  else
    path_step_with<false>(p, st);
}

// The AOVs: one value of the primary ray, in all three channels.
// Optical depth and transmittance read the physical medium's sigma_t and density; transmittance
// in the opacity model is (1 - alpha)^count.
OC_HD OC_INLINE Vec3 render_aov(const RenderParams& p, const Ray& ray) {
  if (p.aov == Aov::Count) {
    CountVisitor v;
    traverse(p.tree, ray, 0.0f, oc_inf(), v);
    return Vec3(v.count);
  }
  if (p.aov == Aov::OpticalDepth ||
      (p.aov == Aov::Transmittance && p.scene.model == CloudModel::Physical)) {
    const bool depth = p.aov == Aov::OpticalDepth;
    // The AOVs read the density at run time (leaf_extinction<true>: null for a mesh).
    OpticalDepthVisitor v{RayChords(p.tree.header, ray), leaf_extinction<true>(p), 0.0, oc_inf(),
                          depth ? oc_inf() : 110.0};
    traverse(p.tree, ray, 0.0f, oc_inf(), v);
    return Vec3(depth ? float(v.walk.tau) : transmittance_of(v.walk.tau));
  }
  TransmittanceVisitor v{1.0f - p.scene.alpha, 0.0f, ~0u, p.density};
  traverse(p.tree, ray, 0.0f, oc_inf(), v);
  return Vec3(v.transmittance);
}

// One sample of pixel (i, j), sample number `sample` (0-based): RGB radiance, or the AOV in
// all three channels.
// The beauty sample of model M (p.aov is not read).
template <CloudModel M, bool G, LeafLight L = LeafLight::Runtime>
OC_HD inline Vec3 beauty_sample_for(const RenderParams& p, int i, int j, uint32_t sample) {
  PathState st = path_begin(p, i, j, sample);
  while (st.alive) path_step_for<M, G, L>(p, st);
  return st.radiance;
}

OC_HD inline Vec3 render_sample(const RenderParams& p, int i, int j, uint32_t sample) {
  if (p.aov != Aov::Beauty) return render_aov(p, path_begin(p, i, j, sample).ray);
  if (p.density)
    return p.scene.model == CloudModel::Physical
               ? beauty_sample_for<CloudModel::Physical, true>(p, i, j, sample)
               : beauty_sample_for<CloudModel::OpacityPerLeaf, true>(p, i, j, sample);
  return p.scene.model == CloudModel::Physical
             ? beauty_sample_for<CloudModel::Physical, false>(p, i, j, sample)
             : beauty_sample_for<CloudModel::OpacityPerLeaf, false>(p, i, j, sample);
}

}  // namespace oc
