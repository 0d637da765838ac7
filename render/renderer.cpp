#include "render/renderer.h"

#include <cstring>

#include "base/check.h"
#include "render/kernels.h"
#include "render/scene_fields.h"

namespace oc {

Backend parse_backend(const std::string& s) {
  return parse_enum(kBackendNames, s, "backend");
}
const char* backend_name(Backend b) {
  return enum_name(kBackendNames, b);
}

// Every row of the table (render/scene_fields.h, guarded there), the band's rows included.
bool operator==(const FrameSettings& a, const FrameSettings& b) {
  return fields_equal(kFrameFields, a, b);
}

BackendMemory backend_memory(const Octree& tree, const Scene& scene, const FrameSettings& frame) {
  BackendMemory m;
  // The counts of the arrays where they are: a GPU build leaves only the header on the host.
  const bool on_device = tree.device && tree.nodes.empty();
  const uint64_t bricks = on_device ? tree.device->brick_count : tree.bricks.size();
  const uint64_t codes = on_device ? tree.header.leaf_count : tree.leaf_codes.size();
  const uint64_t coverage =
      on_device ? (tree.device->coverage ? tree.header.leaf_count : 0) : tree.coverage.size();
  const uint64_t upper = on_device ? tree.device->upper64_count : tree.upper64.size();
  m.octree = (upper + bricks) * sizeof(OctreeBrick) + codes * sizeof(uint64_t) + coverage +
             tree.density_bytes();
  const uint64_t pixels = uint64_t(frame.width) * uint64_t(frame.band_rows());
  m.film = pixels * (kFilmSlots * sizeof(double) + 4u);
  if (frame.aov == Aov::Beauty && reads_light_cache(scene))
    m.light_cache = uint64_t(tree.header.leaf_count) * sizeof(float);  // the stratified cache
  return m;
}

RenderParams make_render_params(const OctreeView& tree, const float* light_cache,
                                const uint8_t* coverage, const float* density, const Scene& scene,
                                const Camera& camera, const FrameSettings& frame,
                                const float* density_corners) {
  RenderParams p;
  p.tree = tree;
  p.light_cache = reads_light_cache(scene) ? light_cache : nullptr;
  p.coverage = coverage;
  p.density = density;
  p.density_corners = density_corners;
  p.scene = scene;
  p.camera = make_camera_frame(camera, frame.width, frame.height);
  p.seed = frame.seed;
  p.jitter = frame.jitter;
  p.aov = frame.aov;
  p.pixel_offset = uint32_t(frame.row_begin) * uint32_t(frame.width);
  p.sample_offset = frame.first_sample;
  return p;
}

}  // namespace oc
