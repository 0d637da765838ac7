// Everything a frame needs besides the octree and the camera, as plain data for host and device.
// Units: world (normalised model frame, largest model side = 1); radiance in arbitrary linear
// units; light intensity in radiance units times area (a point light gives irradiance
// intensity * cos / distance^2).
#pragma once

#include <cstdint>

#include "base/enum_names.h"
#include "base/vec3.h"

namespace oc {

enum class SphereMaterial : uint32_t { Glass = 0, Mirror = 1 };
enum class Aov : uint32_t { Beauty = 0, Transmittance = 1, Count = 2, OpticalDepth = 3 };
enum class LightEstimator : uint32_t { ShadowRays = 0, LightCache = 1 };
// The cloud's model: a fixed opacity alpha per leaf a ray crosses (docs/method.md, section 3:
// the model of the report octocloud started from) or a physical medium (extinction per unit
// length, multiple scattering; section 7).
enum class CloudModel : uint32_t { OpacityPerLeaf = 0, Physical = 1 };
// How the physical medium fills a leaf: sigma_t everywhere, or sigma_t times the leaf's coverage
// (the fraction of the leaf inside the mesh's solid, built with the octree).
enum class Density : uint32_t { Uniform = 0, Coverage = 1 };

// Names in scene files, on the command line and in --stats (base/enum_names.h: enum_name,
// parse_enum).
constexpr EnumName<SphereMaterial> kSphereMaterialNames[] = {{SphereMaterial::Glass, "glass"},
                                                             {SphereMaterial::Mirror, "mirror"}};
constexpr EnumName<Aov> kAovNames[] = {{Aov::Beauty, "beauty"},
                                       {Aov::Transmittance, "transmittance"},
                                       {Aov::Count, "count"},
                                       {Aov::OpticalDepth, "optical-depth"}};
// "report", the opacity model's first name, still reads (scene files, --medium); it is written
// "opacity".
constexpr EnumName<CloudModel> kCloudModelNames[] = {{CloudModel::OpacityPerLeaf, "opacity"},
                                                     {CloudModel::Physical, "physical"},
                                                     {CloudModel::OpacityPerLeaf, "report"}};
constexpr EnumName<Density> kDensityNames[] = {{Density::Uniform, "uniform"},
                                               {Density::Coverage, "coverage"}};
constexpr EnumName<LightEstimator> kEstimatorNames[] = {{LightEstimator::ShadowRays, "shadow"},
                                                        {LightEstimator::LightCache, "cache"}};

constexpr uint32_t kMaxVolumeBounces = 1u << 20;
constexpr float kMaxSigmaT = 1e8f;  // per world unit

struct Scene {
  // Sky: constant radiance seen by rays that leave the scene.
  Vec3 sky{0.55f, 0.65f, 0.8f};
  // Lambertian ground plane y = ground_y.
  bool ground = true;
  float ground_y = -0.75f;
  Vec3 ground_albedo{0.6f, 0.6f, 0.6f};
  // Point light of small radius, sampled uniformly on its sphere.
  Vec3 light_position{1.5f, 2.5f, 1.5f};
  Vec3 light_intensity{12.0f, 11.5f, 10.5f};
  float light_radius = 0.05f;
  // Optional glass or mirror sphere.
  bool sphere = false;
  Vec3 sphere_center{0.9f, -0.45f, 0.3f};
  float sphere_radius = 0.3f;
  SphereMaterial sphere_material = SphereMaterial::Glass;
  float sphere_ior = 1.5f;
  Vec3 sphere_tint{1.0f, 1.0f, 1.0f};
  // The cloud (docs/method.md, section 3): opacity per voxel, voxel albedo, transmittance threshold
  // (0 = off), how voxels are lit.
  float alpha = 0.35f;
  Vec3 cloud_albedo{1.0f, 1.0f, 1.0f};
  float threshold = 0.0f;
  LightEstimator estimator = LightEstimator::ShadowRays;
  uint32_t light_cache_samples = 64;  // light-sphere samples averaged per leaf by the cache
  uint32_t max_bounces = 5;           // surface interactions per path
  // The physical medium (model == Physical): extinction sigma_t per world unit in every leaf
  // (times the leaf's coverage with Density::Coverage), single-scattering albedo cloud_albedo,
  // Henyey-Greenstein anisotropy g in (-1, 1), at most max_volume_bounces scattering events per
  // path (Russian roulette from the fourth on). alpha and estimator belong to the opacity model.
  CloudModel model = CloudModel::OpacityPerLeaf;
  float sigma_t = 20.0f;
  float g = 0.0f;
  Density density = Density::Uniform;
  uint32_t max_volume_bounces = 1024;
  // Shadow rays through the physical medium play Russian roulette once their optical depth, less
  // what earlier rounds paid for, passes this (render/medium.h: survival exp(-excess), the
  // survivor's weight raised to match, so the expectation is exact); 0 = off, every shadow ray
  // walks to the light. Default 1: on the CPU the bundled cloud reaches the same error 1.18x
  // sooner than at 4 (and the baked smoke 1.10x), the extra noise a sample about 3%
  // (BENCHMARKS.md, session 16).
  float shadow_roulette = 1.0f;
  // Radiance the physical medium emits where it absorbs (its emission per unit length is
  // sigma_a * emission, sigma_a = sigma_t (1 - albedo)): a glowing cloud; 0, the default, none.
  Vec3 emission{0.0f, 0.0f, 0.0f};
};

// Whether rendering the scene needs the octree's per-leaf coverage (BuildOptions::coverage).
inline bool needs_coverage(const Scene& s) {
  return s.model == CloudModel::Physical && s.density == Density::Coverage;
}

// Exact equality of every field (render/scene.cpp; a compile-time guard there fails when a field
// is added and these were not updated). A frame whose scene compares equal keeps its samples.
bool operator==(const Scene& a, const Scene& b);
inline bool operator!=(const Scene& a, const Scene& b) {
  return !(a == b);
}
// Whether two scenes give the same per-leaf light cache: equal in every field the cache reads
// (the light's position and radius, alpha, threshold, the occluders, the cache's sample count).
bool same_light_cache(const Scene& a, const Scene& b);

}  // namespace oc
