#include "app/frame_pattern.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "app/image_io.h"
#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

FramePattern parse_frame_pattern(const std::string& out) {
  FramePattern p;
  const std::string name = printable_path(out);
  std::string lower = out;
  for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (lower.size() > 4 && lower.compare(lower.size() - 4, 4, ".mp4") == 0) {
    p.video = true;
    return p;
  }
  bool have_number = false;
  std::string* part = &p.prefix;
  for (size_t i = 0; i < out.size(); ++i) {
    if (out[i] != '%') {
      *part += out[i];
      continue;
    }
    if (i + 1 < out.size() && out[i + 1] == '%') {
      *part += '%';
      ++i;
      continue;
    }
    // %d or %0Wd
    size_t j = i + 1;
    int width = 0;
    if (j < out.size() && out[j] == '0') {
      ++j;
      const size_t digits_at = j;
      while (j < out.size() && std::isdigit(static_cast<unsigned char>(out[j])) &&
             j - digits_at < 3)
        width = width * 10 + (out[j++] - '0');
      if (j == digits_at) throw Error(name + ": --turntable: %0 needs a width (%04d)");
    }
    if (j >= out.size() || out[j] != 'd')
      throw Error(name +
                  ": --turntable --out needs one frame number %d or %0Wd (%% for a literal %), "
                  "e.g. frames/%04d.png, or a .mp4 file");
    if (width > 9) throw Error(name + ": --turntable: frame number width over 9 digits");
    if (have_number) throw Error(name + ": --turntable: more than one frame number in --out");
    have_number = true;
    p.width = width;
    part = &p.suffix;
    i = j;
  }
  if (!have_number)
    throw Error(name +
                ": --turntable --out needs a frame number (%d or %04d, e.g. frames/%04d.png) or "
                "a .mp4 file");
  // One folder for all frames: it is made (and checked) once, before the first frame renders.
  if (p.suffix.find('/') != std::string::npos)
    throw Error(name +
                ": --turntable: the frame number must be in the file name, not in a folder "
                "(frames/%04d.png)");
  if (image_format_of(p.suffix) == ImageFormat::Unknown)
    throw Error(name + ": --turntable: unsupported frame format (use .png, .pfm, .exr or .mp4)");
  return p;
}

std::string frame_path(const FramePattern& p, int k) {
  std::string n = std::to_string(k);
  if (int(n.size()) < p.width) n.insert(0, size_t(p.width) - n.size(), '0');
  return p.prefix + n + p.suffix;
}

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string dirs = path;
  size_t start = 0;
  while (start <= dirs.size()) {
    size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::filesystem::path candidate = std::filesystem::path(dir) / program;
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate.string();
    start = end + 1;
  }
  return "";
}

}  // namespace oc
