// Reading the window's back buffer for a screenshot (app/viewer_core/screenshot.h writes it).
#pragma once

#include <cstdint>
#include <vector>

namespace oc {

// glReadPixels of the bound read framebuffer's rectangle (x, y, width, height) (GL's bottom-left
// origin), flipped to rows top to bottom. Call before swapping buffers.
std::vector<uint8_t> read_back_buffer(int x, int y, int width, int height);

}  // namespace oc
