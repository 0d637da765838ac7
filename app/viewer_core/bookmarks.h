// Camera bookmarks: a few saved views (Ctrl+1..4 saves, 1..4 recalls, also in the panel's File
// section). Kept in memory for the session. Plain data, GL-free, UI thread only.
#pragma once

#include <array>
#include <optional>

#include "render/camera.h"

namespace oc {

class CameraBookmarks {
 public:
  static constexpr int kSlots = 4;
  // Slot numbers are 0-based here (key 1 is slot 0); out-of-range slots are ignored.
  void save(int slot, const Camera& camera) {
    if (slot >= 0 && slot < kSlots) slots_[size_t(slot)] = camera;
  }
  // The saved camera, or nothing when the slot is empty.
  std::optional<Camera> recall(int slot) const {
    if (slot < 0 || slot >= kSlots) return std::nullopt;
    return slots_[size_t(slot)];
  }
  bool has(int slot) const { return recall(slot).has_value(); }

 private:
  std::array<std::optional<Camera>, kSlots> slots_{};
};

}  // namespace oc
