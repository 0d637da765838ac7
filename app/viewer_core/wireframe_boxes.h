// The octree's boxes for the wireframe overlay, built once per octree on the CPU (the builder
// thread). World units. Leaves come first (Octree::leaf_box order), then the inner levels from
// depth-1 up to the root: the boxes of level l are the unique prefixes code >> 3 (depth - l) of
// the leaf codes, world box = root_min + cell * root_size / 2^l.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "octree/octree.h"

namespace oc {

struct WireBox {
  float lo[3];  // minimum corner, world units
  float size;   // edge, world units
};
static_assert(sizeof(WireBox) == 16, "one vec4 per box in the GL instance buffer");

struct WireframeBoxes {
  std::vector<WireBox> boxes;      // leaves first, then inner levels
  size_t leaf_boxes = 0;           // boxes[0, leaf_boxes) are leaves
  bool inner_levels = false;       // boxes past leaf_boxes hold every inner level, root included
  size_t tree_leaves = 0;          // leaves in the octree (more than leaf_boxes when capped)
  Vec3d bounds_lo{}, bounds_hi{};  // union of the leaf boxes (world units); empty tree: zeros
  std::string note;                // what was left out, for the panel (empty when nothing)
  // Level l (0 = root, depth = leaves) is boxes[level_first[l], level_first[l] + level_count[l]),
  // with edge root_size / 2^l; a level left out (over the cap) has count 0.
  std::vector<size_t> level_first, level_count;
  double root_size = 0.0;  // world units
  uint32_t depth = 0;
};

// max_boxes caps memory (16 bytes a box): when leaves plus inner nodes exceed it, only leaves are
// kept; when the leaves alone exceed it, the first max_boxes leaves (in Morton order).
WireframeBoxes make_wireframe_boxes(const Octree& tree, size_t max_boxes);

// Which boxes the overlay draws.
enum class WireLevels {
  Readable,  // the finest level whose boxes are at least kReadableBoxPixels wide on screen
  Leaves,    // the leaves (a solid blob at fine resolutions)
  All,       // every level kept, root to leaves
};
constexpr double kReadableBoxPixels = 6.0;
// Boxes whose edge spans fewer pixels than these are drawn as one point each instead of 12 lines
// (app/viewer_core/wireframe_split.h): the outline of their screen rectangle under
// kOutlineBoxPixels, their 12 projected edges under kPointBoxPixels.
constexpr double kOutlineBoxPixels = 4.0;
constexpr double kPointBoxPixels = 12.0;

// How the overlay draws them (app/viewer/wireframe.h), edited in the panel.
struct WireframeStyle {
  WireLevels levels = WireLevels::Readable;
  bool depth_fade = true;                // far edges fade (to a quarter of the opacity)
  float color[3] = {1.0f, 0.75f, 0.2f};  // sRGB
  float opacity = 0.3f;
  double max_outline_px = kOutlineBoxPixels;  // 0: no box as an outline
  double max_point_px = kPointBoxPixels;      // 0: every box as its 12 edges
};

// A run of boxes to draw: boxes[first, first + count).
struct WireRange {
  size_t first = 0, count = 0;
  int level = -1;  // the level drawn, -1 for every level
};

// The level Readable draws: the finest (largest l) whose box edge, root_size / 2^l world units at
// `distance` from the eye, spans at least min_px of an image image_height pixels high under a
// vertical field of view of fov_y_deg; the root when none does; only kept levels count.
int readable_level(const WireframeBoxes& boxes, double distance, double fov_y_deg, int image_height,
                   double min_px = kReadableBoxPixels);
// The boxes the style draws, seen from `distance` (world units, eye to the model's centre).
WireRange wire_range(const WireframeBoxes& boxes, const WireframeStyle& style, double distance,
                     double fov_y_deg, int image_height);

}  // namespace oc
