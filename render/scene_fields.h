// The field tables (base/field_table.h) of the render's settings: Scene, Camera, FrameSettings.
// Keys are the scene file's (README, "Scene files"); units are world units of the normalised
// model frame (largest side 1) unless a row says otherwise. Host code.
#pragma once

#include "base/field_table.h"
#include "render/camera.h"
#include "render/renderer.h"
#include "render/scene.h"

namespace oc {

// clang-format off
constexpr Field<Scene> kSceneFields[] = {
  Field<Scene>("sky", &Scene::sky, "constant radiance of rays that leave the scene")
      .in(0, kUnbounded).with_unit("radiance"),
  Field<Scene>("ground.enabled", &Scene::ground, "a Lambertian ground plane below the model")
      .flagged(kFieldSwitch | kFieldLightCache),
  Field<Scene>("ground.y", &Scene::ground_y, "height of the ground plane")
      .with_unit("world units").flagged(kFieldLightCache),
  Field<Scene>("ground.albedo", &Scene::ground_albedo, "the ground's colour (reflected fraction)")
      .in(0, 1),
  Field<Scene>("light.position", &Scene::light_position, "centre of the spherical light")
      .with_unit("world units").flagged(kFieldLightCache).ui(-20.0f, 20.0f),
  Field<Scene>("light.intensity", &Scene::light_intensity,
               "the light's colour and strength: irradiance intensity * cos / distance^2")
      .in(0, kUnbounded).with_unit("radiance x area").ui(0.0f, 10000.0f),
  Field<Scene>("light.radius", &Scene::light_radius,
               "radius of the light's sphere: larger gives softer shadows")
      .in(0, kUnbounded).with_unit("world units").flagged(kFieldLightCache)
      .ui(0.0f, 2.0f, kFieldLogUi),
  Field<Scene>("sphere.enabled", &Scene::sphere, "a glass or mirror sphere beside the model")
      .flagged(kFieldSwitch | kFieldLightCache),
  Field<Scene>("sphere.center", &Scene::sphere_center, "the sphere's centre")
      .with_unit("world units").flagged(kFieldLightCache),
  Field<Scene>("sphere.radius", &Scene::sphere_radius, "the sphere's radius")
      .in(0, kUnbounded, kFieldLoOpen).with_unit("world units").only_when(&Scene::sphere)
      .flagged(kFieldLightCache),
  Field<Scene>("sphere.material", enum_access<&Scene::sphere_material, kSphereMaterialNames>(),
               "glass refracts, mirror reflects"),
  Field<Scene>("sphere.ior", &Scene::sphere_ior, "the glass's index of refraction")
      .in(1, kUnbounded).only_when(&Scene::sphere),
  Field<Scene>("sphere.tint", &Scene::sphere_tint, "colour the sphere multiplies light by")
      .in(0, 1).only_when(&Scene::sphere),
  Field<Scene>("cloud.alpha", &Scene::alpha,
               "opacity of one leaf: the share of light it stops (0 clear, 1 solid); higher gives a "
               "denser cloud, darker inside")
      .in(0, 1).flagged(kFieldLightCache),
  Field<Scene>("cloud.albedo", &Scene::cloud_albedo,
               "the cloud's colour (physical medium: single-scattering albedo)")
      .in(0, 1),
  Field<Scene>("cloud.threshold", &Scene::threshold,
               "a ray stops once the light left through the cloud falls under this: faster, but what "
               "lies behind is dropped, so the cloud darkens (0 = off)")
      .in(0, 1, kFieldHiOpen).flagged(kFieldLightCache).ui(0.0f, 0.99f),
  Field<Scene>("cloud.estimator", enum_access<&Scene::estimator, kEstimatorNames>(),
               "how leaves are lit: shadow rays trace the light from every hit; the light cache "
               "stores one lighting value a leaf, made once; the same picture in expectation"),
  Field<Scene>("cloud.light_cache_samples", &Scene::light_cache_samples,
               "light-sphere samples the cache averages per leaf")
      .in(1, 1048576).flagged(kFieldLightCache),
  Field<Scene>("max_bounces", &Scene::max_bounces, "surface interactions per path")
      .in(1, 64),
  Field<Scene>("cloud.model", enum_access<&Scene::model, kCloudModelNames>(),
               "opacity: a fixed opacity alpha per leaf crossed; physical: extinction per unit length"),
  Field<Scene>("cloud.sigma_t", &Scene::sigma_t,
               "physical medium: extinction (the model's largest side is 1); higher is denser")
      .in(0, kMaxSigmaT).with_unit("per world unit").ui(1e-3f, 1e4f, kFieldLogUi),
  Field<Scene>("cloud.g", &Scene::g,
               "physical medium: Henyey-Greenstein anisotropy: > 0 forward, < 0 backward, 0 isotropic")
      .in(-1, 1, kFieldLoOpen | kFieldHiOpen).ui(-0.99f, 0.99f),
  Field<Scene>("cloud.density", enum_access<&Scene::density, kDensityNames>(),
               "physical medium: uniform sigma_t, or coverage: sigma_t times each leaf's fraction "
               "inside the solid"),
  Field<Scene>("cloud.max_volume_bounces", &Scene::max_volume_bounces,
               "physical medium: scattering events per path")
      .in(1, kMaxVolumeBounces).ui(1.0f, 4096.0f, kFieldLogUi),
  Field<Scene>("cloud.shadow_roulette", &Scene::shadow_roulette,
               "physical medium: a shadow ray whose optical depth passes this plays Russian "
               "roulette, weighted so the image is unchanged on average: faster in thick clouds, "
               "a little noise where under exp(-depth) of the light passes (0 = off)")
      .in(0, 100).ui(0.0f, 20.0f),
  Field<Scene>("cloud.emission", &Scene::emission,
               "physical medium: radiance it emits where it absorbs, a glowing cloud (0 = none)")
      .in(0, kUnbounded).with_unit("radiance").ui(0.0f, 100.0f),
};

constexpr Field<Camera> kCameraFields[] = {
  Field<Camera>("camera.eye", &Camera::eye, "camera position").with_unit("world units"),
  Field<Camera>("camera.target", &Camera::target, "the point the camera looks at")
      .with_unit("world units"),
  Field<Camera>("camera.up", &Camera::up, "the image's up direction"),
  Field<Camera>("camera.fov_y_deg", &Camera::fov_y_deg, "vertical field of view")
      .in(0, 180, kFieldLoOpen | kFieldHiOpen).with_unit("degrees").ui(5.0f, 120.0f),
};

constexpr Field<FrameSettings> kFrameFields[] = {
  Field<FrameSettings>("size", &FrameSettings::width, "image width").in(1, 16384)
      .with_unit("pixels").element(0),
  Field<FrameSettings>("size", &FrameSettings::height, "image height").in(1, 16384)
      .with_unit("pixels").element(1),
  Field<FrameSettings>("seed", &FrameSettings::seed, "random seed of the sample sequence")
      .in(0, 4294967295.0),
  Field<FrameSettings>("jitter", &FrameSettings::jitter,
                       "rays through random points of each pixel (false: pixel centres)"),
  Field<FrameSettings>("aov", enum_access<&FrameSettings::aov, kAovNames>(),
                       "what the image shows: beauty, transmittance, count or optical depth"),
  // A part of a split render (render --tile, --spp-range): the command line's, not the scene's.
  Field<FrameSettings>("row_begin", &FrameSettings::row_begin, "first row of the film's band")
      .flagged(kFieldNotInFile),
  Field<FrameSettings>("rows", &FrameSettings::rows, "rows of the film's band (0: to the end)")
      .flagged(kFieldNotInFile),
  Field<FrameSettings>("first_sample", &FrameSettings::first_sample,
                       "the sequence's index of the film's first sample")
      .flagged(kFieldNotInFile),
};
// clang-format on

// One guard per struct: a field without its row fails to compile here.
static_assert(covers_every_field(kSceneFields), "Scene: a field has no row");
static_assert(covers_every_field(kCameraFields), "Camera: a field has no row");
static_assert(covers_every_field(kFrameFields), "FrameSettings: a field has no row");

}  // namespace oc
