#include "app/viewer/read_back.h"

#include <cstring>

#include "app/viewer/gl_check.h"
#include "base/check.h"

namespace oc {

std::vector<uint8_t> read_back_buffer(int x, int y, int width, int height) {
  OC_CHECK(width > 0 && height > 0);
  std::vector<uint8_t> rgba(size_t(width) * size_t(height) * 4);
  GL_CHECK(glBindBuffer(GL_PIXEL_PACK_BUFFER, 0));
  GL_CHECK(glPixelStorei(GL_PACK_ALIGNMENT, 4));
  GL_CHECK(glReadPixels(x, y, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data()));
  // GL rows go bottom to top; PNG rows top to bottom.
  const size_t row = size_t(width) * 4;
  std::vector<uint8_t> tmp(row);
  for (int j = 0; j < height / 2; ++j) {
    uint8_t* a = rgba.data() + size_t(j) * row;
    uint8_t* b = rgba.data() + size_t(height - 1 - j) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  for (size_t p = 3; p < rgba.size(); p += 4)
    rgba[p] = 255;  // the window's alpha is not the image's
  return rgba;
}

}  // namespace oc
