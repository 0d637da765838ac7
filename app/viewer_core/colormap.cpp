#include "app/viewer_core/colormap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace oc {

namespace {
// viridis at t = i / 8, i = 0..8 (sRGB).
constexpr Rgb8 kViridisStops[9] = {{68, 1, 84},    {71, 45, 123},  {59, 82, 139},
                                   {44, 114, 142}, {33, 145, 140}, {40, 174, 128},
                                   {94, 201, 98},  {173, 220, 48}, {253, 231, 37}};

std::string short_number(float v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.3g", double(v));
  return s;
}
}  // namespace

Rgb8 viridis(float t) {
  if (!(t > 0.0f)) t = 0.0f;  // NaN too
  if (t > 1.0f) t = 1.0f;
  const float x = t * 8.0f;
  const int i = std::min(7, int(x));
  const float f = x - float(i);
  const Rgb8 a = kViridisStops[i], b = kViridisStops[i + 1];
  auto mix = [f](uint8_t p, uint8_t q) {
    return uint8_t(std::lround(float(p) + (float(q) - float(p)) * f));
  };
  return Rgb8{mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

ValueRange aov_value_range(Aov aov, const std::vector<float>& rgb) {
  if (aov == Aov::Transmittance) return ValueRange{0.0f, 1.0f};
  float hi = 0.0f;
  for (size_t i = 0; i < rgb.size(); i += 3)
    if (std::isfinite(rgb[i])) hi = std::max(hi, rgb[i]);
  return ValueRange{0.0f, hi > 0.0f ? hi : 1.0f};
}

void colormap_image(const std::vector<float>& rgb, int width, int height, ValueRange range,
                    bool flip_y, uint8_t* rgba) {
  const float span = range.hi > range.lo ? range.hi - range.lo : 1.0f;
  for (int j = 0; j < height; ++j) {
    const int out_row = flip_y ? height - 1 - j : j;
    for (int i = 0; i < width; ++i) {
      const size_t in = (size_t(j) * size_t(width) + size_t(i)) * 3;
      const Rgb8 c = viridis((rgb[in] - range.lo) / span);
      uint8_t* o = rgba + (size_t(out_row) * size_t(width) + size_t(i)) * 4;
      o[0] = c.r;
      o[1] = c.g;
      o[2] = c.b;
      o[3] = 255;
    }
  }
}

std::string legend_label(Aov aov, ValueRange range) {
  return std::string(enum_name(kAovNames, aov)) + " " + short_number(range.lo) + " - " +
         short_number(range.hi);
}

}  // namespace oc
