#include "app/progress.h"

#include <unistd.h>

#include <cstdio>

namespace oc {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)),
      enabled_(isatty(2) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressBar::update(double done, double total) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  const double f = total > 0 ? done / total : 1.0;
  const int width = 30, filled = int(f * width + 0.5);
  const double secs = std::chrono::duration<double>(now - start_).count();
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %.0f/%.0f %.1f s%s%s\033[K", label_.c_str(), filled,
               "##############################", width - filled, "", int(f * 100 + 0.5), done,
               total, secs, note_.empty() ? "" : "  ", note_.c_str());
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (enabled_) std::fprintf(stderr, "\n");
}

}  // namespace oc
