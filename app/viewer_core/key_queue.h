// Shortcut keys as events: the window's key callback pushes every press as it happens (GLFW
// delivers press and release separately, even when both fall within one slow frame), the frame
// loop takes them all once a frame. A shortcut therefore does not depend on the frame rate: a key
// pressed and released during a 500 ms frame is seen at the next frame (polling the key state,
// or Dear ImGui 1.86's per-frame key state, would miss it). Keys typed while a text field has the
// keyboard belong to the field and never reach the queue. Key codes are GLFW's (GLFW_KEY_*); no
// GLFW here. UI thread only (GLFW calls key callbacks from glfwPollEvents on that thread).
#pragma once

#include <cstddef>
#include <vector>

namespace oc {

enum class KeyAction { Press, Repeat, Release };

struct KeyEvent {
  int key = 0;   // GLFW_KEY_*
  int mods = 0;  // GLFW_MOD_* bits held at the press
};

class KeyQueue {
 public:
  // Bounds the memory when nobody takes (a minimised window); older presses are dropped first.
  static constexpr size_t kCapacity = 256;

  // From the key callback. text_input: a text field has the keyboard (ImGui's WantTextInput);
  // the key is the field's. Only presses are shortcuts: a held key's repeats and the releases
  // are not queued.
  void push(int key, KeyAction action, int mods, bool text_input) {
    if (text_input || action != KeyAction::Press) return;
    if (events_.size() == kCapacity) events_.erase(events_.begin());
    events_.push_back(KeyEvent{key, mods});
  }
  // Every press since the last take, oldest first.
  std::vector<KeyEvent> take() {
    std::vector<KeyEvent> out;
    out.swap(events_);
    return out;
  }
  size_t size() const { return events_.size(); }

 private:
  std::vector<KeyEvent> events_;
};

}  // namespace oc
