// OpenEXR output (app/image_exr.cpp): float channels read back bit for bit, and `octocloud render
// --out x.exr` holds the same linear floats as --out x.pfm at the same settings.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "app/image_io.h"
#include "app/temporary_folder.h"
#include "base/check.h"

namespace oc {
namespace {

TEST(Exr, FloatsRoundTripUnclamped) {
  if (!have_openexr()) GTEST_SKIP() << "this build has no OpenEXR";
  const TemporaryFolder scratch("oc-exr");
  const std::string& dir = scratch.path();
  const int w = 5, h = 3;
  std::vector<float> rgb(size_t(w) * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = float(i) * 0.37f - 4.0f;  // < 0 and > 1
  rgb[7] = 1e30f;
  rgb[8] = std::numeric_limits<float>::denorm_min();
  write_image(dir + "/a.exr", rgb, w, h, 1.0f);
  int rw = 0, rh = 0;
  const std::vector<float> back = read_exr(dir + "/a.exr", rw, rh);
  EXPECT_EQ(rw, w);
  EXPECT_EQ(rh, h);
  EXPECT_EQ(back, rgb);
}

TEST(Exr, RenderWritesThePfmFloats) {
  if (!have_openexr()) GTEST_SKIP() << "this build has no OpenEXR";
  const TemporaryFolder scratch("oc-exr");
  const std::string& dir = scratch.path();
  const std::string flags = " render --backend cpu --res 0.05 --size 40x30 --spp 2 --seed 7";
  for (const char* ext : {"pfm", "exr"}) {
    const std::string cmd = std::string("'") + OC_BINARY_PATH + "'" + flags + " --out '" + dir +
                            "/x." + ext + "' > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  int pw = 0, ph = 0, ew = 0, eh = 0;
  const std::vector<float> pfm = read_pfm(dir + "/x.pfm", pw, ph);
  const std::vector<float> exr = read_exr(dir + "/x.exr", ew, eh);
  EXPECT_EQ(pw, 40);
  EXPECT_EQ(ph, 30);
  EXPECT_EQ(ew, pw);
  EXPECT_EQ(eh, ph);
  EXPECT_EQ(exr, pfm);  // float channels: the same floats, rows in the same order
}

TEST(Exr, UnknownExtensionNamesExr) {
  EXPECT_EQ(image_format_of("X.EXR"), ImageFormat::Exr);
}

}  // namespace
}  // namespace oc
