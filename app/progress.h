// A progress bar on stderr when it is a terminal; silent otherwise.
#pragma once

#include <chrono>
#include <string>

namespace oc {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  void update(double done, double total);  // prints at most ~10 times a second
  void finish();
  bool enabled() const { return enabled_; }
  // Text shown after the bar (app/noise_estimate.h's progress_note), from the next update on.
  void set_note(std::string note) { note_ = std::move(note); }

 private:
  std::string label_, note_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace oc
