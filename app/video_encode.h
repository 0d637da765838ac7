// A turntable's .mp4 (`octocloud render --turntable N --out turn.mp4`): frames written as PNG into
// a temporary folder, then encoded by ffmpeg (run without a shell, never reading our stdin) into a
// temporary file beside the output, renamed into place when ffmpeg succeeds. Host only.
#pragma once

#include <string>

#include "app/frame_pattern.h"

namespace oc {

// The frame names inside `folder` that encode_video reads: 000000.png, 000001.png ...
FramePattern video_frame_pattern(const std::string& folder);

// Encodes `count` frames named by `frames` (from frame 0) at 30 frames a second, yuv420p in
// ffmpeg's default .mp4 codec (odd sizes padded to even), into `out`. An existing `out` is replaced
// only by a complete video. Throws oc::Error naming `out` with ffmpeg's exit status when it fails.
void encode_video(const std::string& ffmpeg, const FramePattern& frames, int count,
                  const std::string& out);

}  // namespace oc
