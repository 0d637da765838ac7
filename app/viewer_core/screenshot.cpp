#include "app/viewer_core/screenshot.h"

#include <unistd.h>

#include <filesystem>

#include "app/image_io.h"
#include "base/check.h"

namespace oc {

std::string screenshot_file_name(std::time_t when, uint32_t spp, const std::string& ext,
                                 const std::string& note) {
  std::tm local{};
  localtime_r(&when, &local);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", &local);
  return std::string("octocloud-") + stamp + "-" + std::to_string(spp) + "spp" +
         (note.empty() ? "" : "-" + note) + ext;
}

std::string unique_screenshot_path(const std::string& dir, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path base = dir.empty() ? fs::path(name) : fs::path(dir) / name;
  std::error_code ec;
  if (!fs::exists(base, ec)) return base.string();
  const std::string stem = base.stem().string(), ext = base.extension().string();
  for (int k = 2; k < 10000; ++k) {
    const fs::path p = base.parent_path() / (stem + "-" + std::to_string(k) + ext);
    if (!fs::exists(p, ec)) return p.string();
  }
  throw Error(base.string() + ": too many screenshots with this name");
}

bool prepare_screenshot_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  bool created = false;
  if (!fs::exists(dir, ec)) {
    created = fs::create_directories(dir, ec);
    if (ec || !created)
      throw Error("--screenshot-dir " + dir + ": cannot create the folder: " +
                  (ec ? ec.message() : std::string("unknown reason")));
  }
  if (!fs::is_directory(dir, ec)) throw Error("--screenshot-dir " + dir + ": is not a folder");
  if (::access(dir.c_str(), W_OK) != 0)
    throw Error("--screenshot-dir " + dir + ": the folder is not writable");
  return created;
}

void save_screenshot(const std::string& path, const std::vector<uint8_t>& rgba, int width,
                     int height) {
  OC_CHECK_EQ(rgba.size(), size_t(width) * size_t(height) * 4);
  write_png_rgba(path, rgba.data(), width, height);
}

}  // namespace oc
