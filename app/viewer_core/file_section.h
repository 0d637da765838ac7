// What the panel's File section shows (FileInfo) and asks for (FileActions): open a model by
// path, the recent models, reload, save the scene, copy the command, camera bookmarks and the
// turntable. Plain data, GL-free; the section is app/viewer/panel_file.cpp, the actions
// app/viewer/viewer_handoff.cpp.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "app/viewer_core/bookmarks.h"

namespace oc {

struct FileInfo {
  std::vector<std::string> recent;                        // most recent first
  std::array<bool, CameraBookmarks::kSlots> bookmarks{};  // which slots hold a view
  bool turntable = false;                                 // the auto-orbit is on
  float turntable_deg_per_s = 30.0f;
  std::string last_scene;    // the scene file last saved
  std::string last_command;  // the command last copied
  // The model that failed to load while no model is shown (the start model, or one opened
  // since): the section opens with this path in its field, focused, so the user can correct it.
  std::string failed_model;
};

struct FileActions {
  std::string open_path;  // open this model (the Open entry or a recent one); empty: none
  bool reload = false;    // load the shown model again from its file
  bool save_scene = false;
  bool copy_command = false;
  bool toggle_turntable = false;
  float turntable_deg_per_s = 0.0f;  // > 0: the speed was edited
  int save_bookmark = -1;            // slot, 0-based; -1: none
  int recall_bookmark = -1;
};

}  // namespace oc
