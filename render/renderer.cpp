#include "render/renderer.h"

#include <cstring>

#include "base/check.h"
#include "base/field_count.h"
#include "render/kernels.h"

namespace oc {

Backend parse_backend(const std::string& s) {
  return parse_enum(kBackendNames, s, "backend");
}
const char* backend_name(Backend b) {
  return enum_name(kBackendNames, b);
}

static_assert(field_count<FrameSettings>() == 8, "FrameSettings changed: update operator==");

bool operator==(const FrameSettings& a, const FrameSettings& b) {
  return a.width == b.width && a.height == b.height && a.seed == b.seed && a.jitter == b.jitter &&
         a.aov == b.aov && a.row_begin == b.row_begin && a.rows == b.rows &&
         a.first_sample == b.first_sample;
}

BackendMemory backend_memory(const Octree& tree, const Scene& scene, const FrameSettings& frame) {
  BackendMemory m;
  m.octree = uint64_t(tree.brick_base) * sizeof(OctreeNode) +
             uint64_t(tree.bricks.size()) * sizeof(OctreeBrick) +
             uint64_t(tree.leaf_codes.size()) * sizeof(uint64_t) + uint64_t(tree.coverage.size());
  const uint64_t pixels = uint64_t(frame.width) * uint64_t(frame.band_rows());
  m.film = pixels * (kFilmSlots * sizeof(double) + 4u);
  if (frame.aov == Aov::Beauty && reads_light_cache(scene))
    m.light_cache = uint64_t(tree.header.leaf_count) * sizeof(float);  // the stratified cache
  return m;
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
  p.pixel_offset = uint32_t(frame.row_begin) * uint32_t(frame.width);
  p.sample_offset = frame.first_sample;
  return p;
}

}  // namespace oc
