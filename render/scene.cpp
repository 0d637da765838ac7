#include "render/scene.h"

#include "render/scene_fields.h"

namespace oc {

// Every row of the table (render/scene_fields.h), whose guard fails to compile when a field has
// none.
bool operator==(const Scene& a, const Scene& b) {
  return fields_equal(kSceneFields, a, b);
}

// The cache holds T(x, y) / |y - x|^2 from each leaf centre to the light's sphere
// (render/kernels.h): the rows flagged kFieldLightCache, the light's position and radius, the
// cloud's alpha and threshold, the sphere and the ground as occluders, its sample count; not the
// sky, the colours, the light's intensity, the estimator, the bounce counts or the physical
// medium's fields (a physical render never reads the cache).
bool same_light_cache(const Scene& a, const Scene& b) {
  return fields_equal(kSceneFields, a, b, kFieldLightCache);
}

}  // namespace oc
