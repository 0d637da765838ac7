#include "render/scene.h"

#include "base/field_count.h"

namespace oc {

namespace {
bool same(const Vec3& a, const Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}
}  // namespace

// Adding a field to Scene: compare it in operator==, decide whether the light cache reads it
// (same_light_cache), then update this count.
static_assert(field_count<Scene>() == 24, "Scene changed: update operator== and same_light_cache");

bool operator==(const Scene& a, const Scene& b) {
  return same(a.sky, b.sky) && a.ground == b.ground && a.ground_y == b.ground_y &&
         same(a.ground_albedo, b.ground_albedo) && same(a.light_position, b.light_position) &&
         same(a.light_intensity, b.light_intensity) && a.light_radius == b.light_radius &&
         a.sphere == b.sphere && same(a.sphere_center, b.sphere_center) &&
         a.sphere_radius == b.sphere_radius && a.sphere_material == b.sphere_material &&
         a.sphere_ior == b.sphere_ior && same(a.sphere_tint, b.sphere_tint) && a.alpha == b.alpha &&
         same(a.cloud_albedo, b.cloud_albedo) && a.threshold == b.threshold &&
         a.estimator == b.estimator && a.light_cache_samples == b.light_cache_samples &&
         a.max_bounces == b.max_bounces && a.model == b.model && a.sigma_t == b.sigma_t &&
         a.g == b.g && a.density == b.density && a.max_volume_bounces == b.max_volume_bounces;
}

// The cache holds T(x, y) / |y - x|^2 from each leaf centre to the light's sphere
// (render/kernels.h): it reads the light's position and radius, the cloud's alpha and threshold,
// the sphere and the ground as occluders, its sample count; not the sky, the colours,
// the light's intensity, the estimator, the bounce counts or the physical medium's fields (a
// physical render never reads the cache).
bool same_light_cache(const Scene& a, const Scene& b) {
  return same(a.light_position, b.light_position) && a.light_radius == b.light_radius &&
         a.alpha == b.alpha && a.threshold == b.threshold && a.sphere == b.sphere &&
         same(a.sphere_center, b.sphere_center) && a.sphere_radius == b.sphere_radius &&
         a.ground == b.ground && a.ground_y == b.ground_y &&
         a.light_cache_samples == b.light_cache_samples;
}

}  // namespace oc
