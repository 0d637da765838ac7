// Which of the wireframe's boxes are drawn as one point each and which as 12 lines, by the size of
// the box on screen (app/viewer/wireframe.h). On software GL (Mesa llvmpipe) 12 lines cost about
// 1 us each whatever the box's size; one point that covers the box's screen rectangle, its
// fragment shader drawing the 12 projected edges (or, for a tiny box, the rectangle's outline),
// costs a few times less up to boxes of about 12 pixels and draws the same pixels. Computed on
// the CPU each frame (world units in, pixels out).
#pragma once

#include <cstdint>
#include <vector>

#include "app/viewer_core/wireframe_boxes.h"
#include "render/camera.h"

namespace oc {

// Indices into WireframeBoxes::boxes of one range, split in two; together they hold every box of
// the range once, in the range's order.
struct WireSplit {
  std::vector<uint32_t> outlines;  // tiny on screen: one point, its rectangle's outline
  std::vector<uint32_t> points;    // small on screen: one point, its 12 projected edges
  std::vector<uint32_t> edges;     // large on screen, or reaching to or behind the eye: 12 lines
};

// Edge of `box` in pixels on an image image_height pixels high, at the depth (along the view
// direction, world units) of its centre; 0 or negative depth gives +infinity.
double box_pixels(const WireBox& box, const Camera& camera, int image_height);

// Splits boxes[range]: a box that lies wholly in front of the eye (its centre deeper than its half
// diagonal) goes to `outlines` when its edge (box_pixels) is under max_outline_px pixels, to
// `points` when under max_point_px; every other box to `edges`. Reuses the vectors' memory.
void split_wire_boxes(const WireframeBoxes& boxes, const WireRange& range, const Camera& camera,
                      int image_height, double max_outline_px, double max_point_px, WireSplit& out);

}  // namespace oc
