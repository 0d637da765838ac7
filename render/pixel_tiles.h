// The order in which a launch's threads take pixels: 8 x 4 tiles, so the 32 threads of a warp
// trace neighbouring rays (they diverge less than a 32 x 1 strip of a row). Thread t of a launch
// over a W x H image (or film band) draws the pixel tile_pixel(t) gives; the launch pads the
// image to whole tiles and the padding threads return. Only the CUDA backend uses it (the CPU
// backend walks pixels in rows, one thread at a time). Measured in bench/oc_trav_bench.cu and
// BENCHMARKS.md (issue 19: 1.10-1.28x for the traversal on an H100). Host and device code.
#pragma once

#include <cstdint>

#include "base/hostdev.h"

namespace oc {

constexpr uint32_t kTileWidth = 8, kTileHeight = 4;  // pixels; kTileWidth * kTileHeight = 32

// Threads of a tiled launch over a w x h image: w and h rounded up to whole tiles.
OC_HD OC_INLINE uint64_t tiled_launch_size(uint32_t w, uint32_t h) {
  return uint64_t((w + kTileWidth - 1) / kTileWidth * kTileWidth) *
         uint64_t((h + kTileHeight - 1) / kTileHeight * kTileHeight);
}

// Pixel (x, y) of thread t of a tiled launch; false for the padding past the right or bottom
// edge. Tiles are numbered in rows; within a tile, lanes in rows of kTileWidth.
OC_HD OC_INLINE bool tile_pixel(uint32_t t, uint32_t w, uint32_t h, uint32_t& x, uint32_t& y) {
  const uint32_t tiles_x = (w + kTileWidth - 1) / kTileWidth;
  const uint32_t tile = t / (kTileWidth * kTileHeight), lane = t % (kTileWidth * kTileHeight);
  x = tile % tiles_x * kTileWidth + lane % kTileWidth;
  y = tile / tiles_x * kTileHeight + lane / kTileWidth;
  return x < w && y < h;
}

// A per-pixel kernel (k(pixel), pixel = y * w + x) run in tile order.
template <class Kernel>
struct TiledPixels {
  Kernel k;
  uint32_t w, h;
  OC_HD void operator()(uint32_t t) const {
    uint32_t x, y;
    if (tile_pixel(t, w, h, x, y)) k(y * w + x);
  }
};

}  // namespace oc
