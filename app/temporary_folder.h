// A scratch folder that cleans up after itself: a turntable's .mp4 frames (app/video_encode.h),
// tests' files. Host only.
#pragma once

#include <string>

namespace oc {

// A new empty folder under the temporary directory ($TMPDIR or /tmp), removed with what it
// holds when this goes out of scope. Throws oc::Error when it cannot be made.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& stem);
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace oc
