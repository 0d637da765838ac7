#include "app/viewer_core/wireframe_boxes.h"

#include <algorithm>
#include <cmath>

#include "octree/morton.h"

namespace oc {

WireframeBoxes make_wireframe_boxes(const Octree& tree, size_t max_boxes) {
  WireframeBoxes out;
  const OctreeHeader& h = tree.header;
  const size_t leaves = tree.leaf_codes.size();
  out.tree_leaves = leaves;
  out.depth = h.depth;
  out.root_size = h.root_size;
  out.level_first.assign(size_t(h.depth) + 1, 0);
  out.level_count.assign(size_t(h.depth) + 1, 0);
  if (leaves == 0) return out;
  const size_t inner = h.node_count;
  out.inner_levels = leaves + inner <= max_boxes;
  out.leaf_boxes = std::min(leaves, max_boxes);
  out.boxes.reserve(out.leaf_boxes + (out.inner_levels ? inner : 0));

  Vec3d lo_all(INFINITY), hi_all(-INFINITY);
  for (size_t i = 0; i < leaves; ++i) {
    Vec3d lo, hi;
    tree.leaf_box(uint32_t(i), lo, hi);
    lo_all = vmin(lo_all, lo);
    hi_all = vmax(hi_all, hi);
    if (i < out.leaf_boxes)
      out.boxes.push_back(WireBox{{float(lo.x), float(lo.y), float(lo.z)}, float(h.resolution)});
  }
  out.bounds_lo = lo_all;
  out.bounds_hi = hi_all;
  out.level_first[h.depth] = 0;
  out.level_count[h.depth] = out.leaf_boxes;

  if (out.inner_levels) {
    // Leaf codes are sorted (Morton order), so the prefixes of each level come sorted too and
    // uniqueness is a comparison with the previous one.
    for (int level = int(h.depth) - 1; level >= 0; --level) {
      const unsigned shift = 3u * unsigned(int(h.depth) - level);
      const double cell_size = std::ldexp(h.root_size, -level);
      out.level_first[size_t(level)] = out.boxes.size();
      bool first = true;
      uint64_t previous = 0;
      for (uint64_t code : tree.leaf_codes) {
        const uint64_t prefix = code >> shift;
        if (!first && prefix == previous) continue;
        first = false;
        previous = prefix;
        uint32_t x, y, z;
        morton_decode(prefix, x, y, z);
        out.boxes.push_back(
            WireBox{{float(h.root_min.x + x * cell_size), float(h.root_min.y + y * cell_size),
                     float(h.root_min.z + z * cell_size)},
                    float(cell_size)});
      }
      out.level_count[size_t(level)] = out.boxes.size() - out.level_first[size_t(level)];
    }
  } else if (out.leaf_boxes < leaves) {
    out.note = "wireframe: first " + std::to_string(out.leaf_boxes) + " of " +
               std::to_string(leaves) + " leaves (cap), no inner levels";
  } else {
    out.note = "wireframe: leaves only (" + std::to_string(leaves + inner) +
               " boxes with inner levels is over the cap)";
  }
  return out;
}

int readable_level(const WireframeBoxes& b, double distance, double fov_y_deg, int image_height,
                   double min_px) {
  if (b.level_count.empty()) return 0;
  const int depth = int(b.depth);
  if (!b.inner_levels) return depth;  // only the leaves were kept
  const double d = std::max(distance, 1e-9);
  // World units per pixel at that distance.
  const double world_per_px =
      2.0 * d * std::tan(fov_y_deg * M_PI / 360.0) / double(std::max(1, image_height));
  for (int level = depth; level > 0; --level)
    if (std::ldexp(b.root_size, -level) >= min_px * world_per_px) return level;
  return 0;
}

WireRange wire_range(const WireframeBoxes& b, const WireframeStyle& style, double distance,
                     double fov_y_deg, int image_height) {
  WireRange r;
  if (b.boxes.empty()) return r;
  switch (style.levels) {
    case WireLevels::All:
      r.count = b.boxes.size();
      return r;
    case WireLevels::Leaves:
      r.count = b.leaf_boxes;
      r.level = int(b.depth);
      return r;
    case WireLevels::Readable:
      break;
  }
  r.level = readable_level(b, distance, fov_y_deg, image_height);
  r.first = b.level_first[size_t(r.level)];
  r.count = b.level_count[size_t(r.level)];
  return r;
}

}  // namespace oc
