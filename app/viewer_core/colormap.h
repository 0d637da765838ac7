// The perceptual colour map of the AOV views (count, transmittance, optical depth): viridis
// (van der Walt and Smith, matplotlib 1.5), as linear interpolation between nine colours of the
// published table sampled at t = 0, 1/8, ..., 1 (sRGB, 8 bits). Lightness rises monotonically with
// t, so darker is less. Host code, no GL.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/scene.h"

namespace oc {

struct Rgb8 {
  uint8_t r = 0, g = 0, b = 0;
};

// t in [0, 1] (clamped; NaN reads as 0) to sRGB.
Rgb8 viridis(float t);

// The values the colour map spans: [lo, hi] maps to t = 0 .. 1.
struct ValueRange {
  float lo = 0.0f, hi = 1.0f;
};

// The range an AOV image is shown with: transmittance [0, 1] (its full range, so images compare);
// count and optical depth [0, largest finite value of the image] (1 when all are 0). rgb: the
// film's means, three floats a pixel (the AOV is in every channel).
ValueRange aov_value_range(Aov aov, const std::vector<float>& rgb);

// Colours the film's means (rows top to bottom) into RGBA8; flip_y writes rows bottom to top (GL
// texture order). rgba: width * height * 4 bytes, host memory.
void colormap_image(const std::vector<float>& rgb, int width, int height, ValueRange range,
                    bool flip_y, uint8_t* rgba);

// The legend's label, e.g. "count 0 - 37" or "transmittance 0 - 1": the digits the range needs.
std::string legend_label(Aov aov, ValueRange range);

}  // namespace oc
