// Shortcut keys as events: the window's key callback pushes every press as it happens (GLFW
// delivers press and release separately, even when both fall within one slow frame), the frame
// loop takes them all once a frame. A shortcut therefore does not depend on the frame rate: a key
// pressed and released during a 500 ms frame is seen at the next frame (polling the key state,
// or Dear ImGui 1.86's per-frame key state, would miss it). Keys typed while a text field has the
// keyboard belong to the field and never reach the queue. Key codes are GLFW's (GLFW_KEY_*); no
// GLFW here. UI thread only (GLFW calls key callbacks from glfwPollEvents on that thread).
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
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

// Key and character events for Dear ImGui 1.86, whose text fields read the key state once a frame
// (io.KeysDown at NewFrame) and, within a frame, take the typed characters before the keys: a
// press and its release within one slow frame would leave the state unchanged and the field
// would never see the key (Enter lost), and a character typed after a key in the same frame would
// be applied before it. The window's callbacks push every event here instead of handing it to
// ImGui at once; before each NewFrame the frame loop drains the events in order and stops, the
// rest waiting for the next frame, at
//   - an event of a key ImGui reads (its key map: Enter, Backspace, arrows, Ctrl+A/C/V/X/Y/Z's
//     letters, and the modifiers) that already changed state in this frame, or
//   - a character after a press of such a key in this frame.
// Other keys (letters typed as characters) pass at once. So a tap holds its key down for one
// frame, Ctrl+A typed fast still selects all, and typing keeps its order; a path of 30
// characters takes a few frames, not one a letter. Repeats carry no state in ImGui 1.86 (it
// repeats held keys itself) and pass through. UI thread only.
struct KeyStateEvent {
  int key = 0, scancode = 0, mods = 0;
  KeyAction action = KeyAction::Press;
  unsigned int character = 0;  // a typed character instead of a key event when not 0
};

class KeyStateReplay {
 public:
  // Bounds the memory when no frame drains (a minimised window); older events are dropped first.
  static constexpr size_t kCapacity = 512;

  // Which keys ImGui reads the state of (GLFW key codes); until set, every key.
  void set_read_keys(std::vector<int> keys) { read_keys_ = std::move(keys); }

  void push(const KeyStateEvent& e) {
    if (events_.size() == kCapacity) events_.erase(events_.begin());
    events_.push_back(e);
  }
  // Calls apply(event) for this frame's events, oldest first; keeps the rest.
  template <class Apply>
  void drain_for_frame(Apply&& apply) {
    std::vector<int> changed;  // read keys whose state this frame's events set
    bool read_key_pressed = false;
    size_t i = 0;
    for (; i < events_.size(); ++i) {
      const KeyStateEvent& e = events_[i];
      if (e.character != 0) {
        if (read_key_pressed) break;
      } else if (e.action != KeyAction::Repeat && is_read(e.key)) {
        if (std::find(changed.begin(), changed.end(), e.key) != changed.end()) break;
        changed.push_back(e.key);
        read_key_pressed = read_key_pressed || e.action == KeyAction::Press;
      }
      apply(e);
    }
    events_.erase(events_.begin(), events_.begin() + std::ptrdiff_t(i));
  }
  size_t size() const { return events_.size(); }

 private:
  bool is_read(int key) const {
    return read_keys_.empty() ||
           std::find(read_keys_.begin(), read_keys_.end(), key) != read_keys_.end();
  }
  std::vector<KeyStateEvent> events_;
  std::vector<int> read_keys_;
};

}  // namespace oc
