// Undo and redo of the viewer's settings (issue 22): the scene (cloud, medium, light, ground,
// sky), the octree's resolution and fill, the exposure and the target spp. Not the camera (an
// orbit is not a step to undo; bookmarks keep views). A change becomes one step once the settings
// have held still for `settle` seconds, so a slider's drag is one step, not a hundred. Host code,
// no GL.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "octree/octree.h"
#include "render/scene.h"

namespace oc {

struct UndoState {
  Scene scene;
  double resolution = 0.02;
  Fill fill = Fill::Shell;
  Interpolation interpolation = Interpolation::Box;  // a volume model's
  float exposure = 1.0f;
  uint32_t target_spp = 64;
  bool operator==(const UndoState& o) const {
    return scene == o.scene && resolution == o.resolution && fill == o.fill &&
           interpolation == o.interpolation && exposure == o.exposure && target_spp == o.target_spp;
  }
  bool operator!=(const UndoState& o) const { return !(*this == o); }
};

class SettingsHistory {
 public:
  explicit SettingsHistory(double settle_seconds = 0.4, size_t max_steps = 100)
      : settle_(settle_seconds), max_(max_steps) {}
  // The settings now, at time t (seconds, any clock that only goes forward). The first call sets
  // the starting point.
  void observe(const UndoState& now, double t);
  // The state to go back to (the last step, or the start of a change still settling), or none.
  // The viewer applies it; observe then sees no new step.
  std::optional<UndoState> undo(const UndoState& now);
  std::optional<UndoState> redo(const UndoState& now);
  size_t undo_steps() const { return undo_.size(); }
  size_t redo_steps() const { return redo_.size(); }

 private:
  void push_undo(const UndoState& s);
  double settle_;
  size_t max_;
  bool started_ = false;
  UndoState committed_;  // the last settled state
  std::optional<UndoState> pending_;
  double pending_since_ = 0.0;
  std::vector<UndoState> undo_, redo_;
};

}  // namespace oc
