// Messages shown over the image for a few seconds (a saved screenshot or scene, a copied command,
// a model that failed to load), so that every save and error is seen where people look, not only
// inside the panel. Errors stay until dismissed or replaced. GL-free, UI thread only.
#pragma once

#include <chrono>
#include <deque>
#include <string>

namespace oc {

class Toasts {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr size_t kMax = 4;
  static constexpr double kSeconds = 6.0;  // how long an information stays

  struct Toast {
    std::string text;
    bool error = false;  // errors stay until dismiss_errors()
    Clock::time_point until;
  };

  void info(const std::string& text, Clock::time_point now = Clock::now()) {
    push(Toast{text, false, now + seconds(kSeconds)});
  }
  void error(const std::string& text, Clock::time_point now = Clock::now()) {
    push(Toast{text, true, now});
  }
  // The toasts still shown at `now`, oldest first.
  const std::deque<Toast>& shown(Clock::time_point now = Clock::now()) {
    for (auto it = items_.begin(); it != items_.end();)
      it = (!it->error && it->until <= now) ? items_.erase(it) : it + 1;
    return items_;
  }
  void dismiss_errors() {
    for (auto it = items_.begin(); it != items_.end();) it = it->error ? items_.erase(it) : it + 1;
  }

 private:
  static Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }
  void push(Toast t) {
    items_.push_back(std::move(t));
    while (items_.size() > kMax) items_.pop_front();
  }
  std::deque<Toast> items_;
};

}  // namespace oc
