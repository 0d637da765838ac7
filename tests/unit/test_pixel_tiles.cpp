// render/pixel_tiles.h: a tiled launch visits every pixel of the image exactly once, whatever
// the image size (whole tiles or not), and a warp's 32 threads lie in one 8 x 4 tile.
#include <gtest/gtest.h>

#include <vector>

#include "render/pixel_tiles.h"

namespace oc {
namespace {

TEST(PixelTiles, EveryPixelOnceForAnySize) {
  for (uint32_t w : {1u, 7u, 8u, 9u, 33u, 640u, 1921u})
    for (uint32_t h : {1u, 3u, 4u, 5u, 17u, 1080u}) {
      std::vector<int> seen(size_t(w) * h, 0);
      const uint64_t n = tiled_launch_size(w, h);
      EXPECT_EQ(n % 32u, 0u);
      EXPECT_GE(n, uint64_t(w) * h);
      EXPECT_LT(n, uint64_t(w + 8) * (h + 4));
      uint64_t inside = 0;
      for (uint32_t t = 0; t < n; ++t) {
        uint32_t x, y;
        if (!tile_pixel(t, w, h, x, y)) continue;
        ASSERT_LT(x, w);
        ASSERT_LT(y, h);
        ++seen[size_t(y) * w + x];
        ++inside;
      }
      EXPECT_EQ(inside, uint64_t(w) * h) << w << "x" << h;
      for (int s : seen) ASSERT_EQ(s, 1) << w << "x" << h;
    }
}

TEST(PixelTiles, AWarpIsOneTile) {
  const uint32_t w = 1920, h = 1080;
  for (uint32_t warp = 0; warp < tiled_launch_size(w, h) / 32; warp += 997) {
    uint32_t x0, y0;
    tile_pixel(warp * 32, w, h, x0, y0);
    EXPECT_EQ(x0 % 8, 0u);
    EXPECT_EQ(y0 % 4, 0u);
    for (uint32_t lane = 0; lane < 32; ++lane) {
      uint32_t x, y;
      tile_pixel(warp * 32 + lane, w, h, x, y);
      EXPECT_EQ(x, x0 + lane % 8);
      EXPECT_EQ(y, y0 + lane / 8);
    }
  }
}

TEST(PixelTiles, KernelGetsRowMajorPixelIndices) {
  const uint32_t w = 13, h = 6;
  std::vector<int> hits(w * h, 0);
  struct Mark {
    int* hits;
    void operator()(uint32_t pixel) const { ++hits[pixel]; }
  };
  const TiledPixels<Mark> k{Mark{hits.data()}, w, h};
  for (uint32_t t = 0; t < tiled_launch_size(w, h); ++t) k(t);
  for (int v : hits) EXPECT_EQ(v, 1);
}

}  // namespace
}  // namespace oc
