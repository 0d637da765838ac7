// Output names of a frame sequence (`octocloud render --turntable N --out PATTERN`): a printf
// pattern with one frame number (%d or %0Wd, W <= 9; %% is a literal %), or a video file (.mp4)
// encoded by ffmpeg from frames written to a temporary folder. Host only.
#pragma once

#include <string>

namespace oc {

struct FramePattern {
  bool video = false;  // .mp4: frames go to a temporary folder, then through ffmpeg
  std::string prefix;  // text before the number (%% already turned into %)
  std::string suffix;  // text after it, the image extension included
  int width = 0;       // zero-padded digits (0: as many as the number needs)
};

// Checks and splits `out`; throws oc::Error naming what is wrong: no frame number, two of them,
// another % directive, a number in a folder name, an unsupported image extension (.png,
// .pfm, .exr), a width over 9.
FramePattern parse_frame_pattern(const std::string& out);
// The file name of frame k (k >= 0).
std::string frame_path(const FramePattern& p, int k);

// The full path of `program` on $PATH (an executable regular file), or "" when there is none.
std::string find_on_path(const std::string& program);

}  // namespace oc
