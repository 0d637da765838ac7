// Replays every fuzz seed and every input that ever failed a fuzz target (tests/fuzz) through
// the same code the libFuzzer binaries run: each must be accepted or refused with oc::Error,
// never crash or throw anything else (under the sanitizer build, never trip a sanitizer).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.h"

namespace {

namespace fs = std::filesystem;

size_t replay(const std::string& target, int (*run)(const uint8_t*, size_t)) {
  size_t n = 0;
  for (const char* kind : {"seeds", "regressions"}) {
    const fs::path dir = fs::path(OC_FUZZ_DIR) / kind / target;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (!e.is_regular_file() || e.path().filename().string()[0] == '.') continue;
      std::ifstream in(e.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW(run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
      ++n;
    }
  }
  return n;
}

TEST(FuzzRegressions, Obj) {
  EXPECT_GT(replay("obj", oc::fuzz::run_obj), 0u);
}
TEST(FuzzRegressions, Ply) {
  EXPECT_GT(replay("ply", oc::fuzz::run_ply), 0u);
}
TEST(FuzzRegressions, PlyGz) {
  EXPECT_GT(replay("ply_gz", oc::fuzz::run_ply_gz), 0u);
}
TEST(FuzzRegressions, Scene) {
  EXPECT_GT(replay("scene", oc::fuzz::run_scene), 0u);
}
TEST(FuzzRegressions, Part) {
  EXPECT_GT(replay("part", oc::fuzz::run_part), 0u);
}

}  // namespace
