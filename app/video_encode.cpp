#include "app/video_encode.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <vector>

#include "base/check.h"
#include "mesh/input_limits.h"

namespace oc {

namespace {

// A path as ffmpeg's file protocol: "file:" first, so that a name starting with '-' is not an
// option and one holding ':' is not another protocol.
std::string file_url(const std::string& path) {
  return "file:" + path;
}

// '%' doubled: ffmpeg's image2 input reads the pattern printf-style.
std::string escape_percent(const std::string& s) {
  std::string e;
  for (char c : s) e += c == '%' ? std::string("%%") : std::string(1, c);
  return e;
}

}  // namespace

FramePattern video_frame_pattern(const std::string& folder) {
  FramePattern p;
  p.prefix = folder + "/";
  p.suffix = ".png";
  p.width = 6;
  return p;
}

void encode_video(const std::string& ffmpeg, const FramePattern& frames, int count,
                  const std::string& out) {
  const std::filesystem::path target(out);
  // Beside the output (so that the rename stays on one file system) and hidden; its format is
  // given by -f mp4, not by its name.
  const std::string partial =
      (target.parent_path() / ("." + target.filename().string() + ".partial")).string();
  const std::string input = escape_percent(frames.prefix) + "%06d" + escape_percent(frames.suffix);
  // -nostdin: ffmpeg neither reads our terminal (where it would stop a background job) nor eats
  // the input of a script that runs us.
  std::vector<std::string> args = {ffmpeg,
                                   "-nostdin",
                                   "-y",
                                   "-loglevel",
                                   "error",
                                   "-framerate",
                                   "30",
                                   "-start_number",
                                   "0",
                                   "-i",
                                   file_url(input),
                                   "-vf",
                                   "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-f",
                                   "mp4",
                                   file_url(partial)};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cerr << "encoding " << count << " frames with " << ffmpeg << "\n";
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string("cannot start ffmpeg: ") + std::strerror(errno));
  if (pid == 0) {
    ::execv(ffmpeg.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::error_code ec;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(partial, ec);
    throw Error(printable_path(out) + ": ffmpeg failed (" +
                (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                   : std::string("killed by a signal")) +
                ")");
  }
  std::filesystem::rename(partial, out, ec);
  if (ec) {
    std::filesystem::remove(partial, ec);
    throw Error(printable_path(out) +
                ": cannot move the encoded video into place: " + ec.message());
  }
}

}  // namespace oc
