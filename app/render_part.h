// Parts of one render for `octocloud merge`: a band of whole rows (`render --tile I/N`) and/or a
// range of the progressive sample sequence (`render --spp-range A:B`), each written as a linear
// image with a description beside it (IMAGE.json, since PFM has no metadata). Host only.
//
// Why parts merge exactly: a pixel's samples depend only on (seed, the pixel's index in the whole
// image, the sample's index in the sequence) (base/rng.h, render/integrator.h: path_begin), the
// light cache only on the scene and the octree, and the CPU groups samples into passes by the
// whole image's size; so a tile's pixels are bit for bit the same pixels of a whole render, and
// sample ranges add up to the whole accumulation up to the rounding of their means.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "app/render_job.h"
#include "octree/octree.h"

namespace oc {

// `--tile I/N`: tile I (0 .. N-1) of N horizontal bands of whole rows. Throws oc::Error.
struct TileSpec {
  int index = 0, count = 1;
};
TileSpec parse_tile(const std::string& text);
// The rows of tile `index` of `count` over an image `height` rows tall: [floor(index * height /
// count), floor((index + 1) * height / count)); bands differ in height by at most one row. Throws
// when count > height (a tile would have no rows).
void tile_rows(const TileSpec& tile, int height, int& row_begin, int& rows);

// `--spp-range A:B`: samples A .. B-1 of the sequence, 0 <= A < B <= 100000000. Throws oc::Error.
struct SampleRange {
  uint32_t begin = 0, end = 0;
};
SampleRange parse_spp_range(const std::string& text);

// What one part holds and everything its pixels depend on.
struct PartInfo {
  int width = 0, height = 0;    // the whole image, pixels
  int row_begin = 0, rows = 0;  // the part's band of rows (the part image is width x rows)
  int tile_index = 0, tile_count = 1;
  uint32_t spp_begin = 0, spp_end = 0;  // samples [spp_begin, spp_end) of the sequence, done
  uint32_t spp_asked_end = 0;           // the end asked for (more than spp_end when interrupted)
  double dropped_samples = 0;           // NaN/inf samples dropped in the part, all pixels
  float exposure = 1.0f;                // for a PNG of the merged image
  std::string backend, device;
  // The inputs that decide every pixel's value (scene, camera, frame, estimator, the octree's
  // content hash): parts merge only when these are equal.
  nlohmann::json render;
};

// The description's path beside a part image: IMAGE.json (e.g. part.pfm.json).
std::string part_info_path(const std::string& image_path);

// The `render` object of a job about to render `tree` with the scene's (final) estimator.
nlohmann::json render_identity(const RenderJob& job, const Octree& tree);
// 64-bit FNV-1a over the octree's nodes, leaf codes and coverage, as 16 hex digits.
std::string octree_content_hash(const Octree& tree);

void write_part_info(const std::string& path, const PartInfo& info);
// Throws oc::Error naming the file when it is missing, not JSON, or lacks a field.
PartInfo read_part_info(const std::string& path);

// The first place two JSON values differ, as a key path ("scene.alpha: 0.35 vs 0.5"); "" when
// equal.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b,
                             const std::string& where = "");

}  // namespace oc
