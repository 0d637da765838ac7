// The light's intensity as the panel shows it (issue 22): a colour (its largest channel 1) and one
// strength number, their product the scene's light.intensity (radiance x area per channel). Host
// code, no GL.
#pragma once

#include <algorithm>

#include "base/vec3.h"

namespace oc {

struct LightColour {
  Vec3 colour{1.0f, 1.0f, 1.0f};  // each channel in [0, 1], the largest 1 (white when dark)
  float strength = 0.0f;          // the largest channel of the intensity
};

inline LightColour split_light(const Vec3& intensity) {
  LightColour c;
  c.strength = std::max({intensity.x, intensity.y, intensity.z, 0.0f});
  if (c.strength > 0.0f)
    c.colour =
        Vec3(std::max(intensity.x, 0.0f) / c.strength, std::max(intensity.y, 0.0f) / c.strength,
             std::max(intensity.z, 0.0f) / c.strength);
  return c;
}

// The intensity back from a colour (any channel in [0, 1]; an all-black colour keeps white) and
// a strength.
inline Vec3 join_light(const LightColour& c) {
  const float m = std::max({c.colour.x, c.colour.y, c.colour.z});
  if (!(m > 0.0f)) return Vec3(c.strength);
  return c.colour * (c.strength / m);
}

}  // namespace oc
