// What the viewer is waiting for, as one line over the image: the step running off the frame
// loop (loading a mesh, building an octree, making the light cache) and its progress. Plain
// data, no GL; the status line of the viewer shows text().
#pragma once

#include <string>

namespace oc {

struct WaitStatus {
  std::string what;        // empty: nothing is being waited for
  float fraction = -1.0f;  // 0..1 done, or negative when unknown

  bool active() const { return !what.empty(); }
  // "building the light cache 42%", or what alone when the fraction is unknown; "" when idle.
  std::string text() const {
    if (what.empty()) return "";
    if (!(fraction >= 0.0f)) return what;
    const int pct = int(fraction * 100.0f + 0.5f);
    return what + " " + std::to_string(pct < 0 ? 0 : pct > 100 ? 100 : pct) + "%";
  }
};

}  // namespace oc
