#include "render/renderer.h"

#include <cstring>

#include "base/check.h"
#include "base/field_count.h"

namespace oc {

Backend parse_backend(const std::string& s) {
  return parse_enum(kBackendNames, s, "backend");
}
const char* backend_name(Backend b) {
  return enum_name(kBackendNames, b);
}

static_assert(field_count<FrameSettings>() == 5, "FrameSettings changed: update operator==");

bool operator==(const FrameSettings& a, const FrameSettings& b) {
  return a.width == b.width && a.height == b.height && a.seed == b.seed && a.jitter == b.jitter &&
         a.aov == b.aov;
}

RenderParams make_render_params(const OctreeView& tree, const float* light_cache,
                                const uint8_t* coverage, const Scene& scene, const Camera& camera,
                                const FrameSettings& frame) {
  RenderParams p;
  p.tree = tree;
  p.light_cache = reads_light_cache(scene) ? light_cache : nullptr;
  p.coverage = coverage;
  p.scene = scene;
  p.camera = make_camera_frame(camera, frame.width, frame.height);
  p.seed = frame.seed;
  p.jitter = frame.jitter;
  p.aov = frame.aov;
  return p;
}

}  // namespace oc
