// oc_image_diff A B: reads two linear images (.pfm, or .exr where built with OpenEXR) and prints
// "relmse R max_abs M width W height H" (relMSE as docs/method.md, section 6, B the reference).
// Exit 1 with a message when either cannot be read or their sizes differ. For the shell tests.
#include <cmath>
#include <iostream>

#include "app/image_io.h"
#include "base/check.h"

namespace {

std::vector<float> read_linear(const std::string& path, int& w, int& h) {
  if (oc::image_format_of(path) == oc::ImageFormat::Exr) return oc::read_exr(path, w, h);
  return oc::read_pfm(path, w, h);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: oc_image_diff A.pfm|A.exr B.pfm|B.exr\n";
    return 2;
  }
  try {
    int wa = 0, ha = 0, wb = 0, hb = 0;
    const std::vector<float> a = read_linear(argv[1], wa, ha);
    const std::vector<float> b = read_linear(argv[2], wb, hb);
    if (wa != wb || ha != hb) {
      std::cerr << "oc_image_diff: sizes differ: " << wa << "x" << ha << " and " << wb << "x" << hb
                << "\n";
      return 1;
    }
    double max_abs = 0;
    for (size_t i = 0; i < a.size(); ++i)
      max_abs = std::max(max_abs, double(std::fabs(a[i] - b[i])));
    std::cout << "relmse " << oc::relative_mse(a, b) << " max_abs " << max_abs << " width " << wa
              << " height " << ha << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "oc_image_diff: " << e.what() << "\n";
    return 1;
  }
}
