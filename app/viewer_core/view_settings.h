// The viewer's editable state (what the panel and the keys change) and the read-only figures the
// panel shows. Plain data shared by the viewer and its panel (app/viewer/panel.h); no GL.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "app/viewer_core/colormap.h"
#include "app/viewer_core/file_section.h"
#include "app/viewer_core/panel_layout.h"
#include "app/viewer_core/volume_choices.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "octree/octree.h"
#include "render/camera.h"
#include "render/scene.h"

namespace oc {

struct ViewSettings {
  Scene scene;               // cloud, light, ground, sky (world units)
  Camera camera;             // the path tracer's camera (world units)
  float exposure = 1.0f;     // tone mapping only: changing it re-tone-maps, it does not reset
  uint32_t target_spp = 64;  // rendering pauses once this many samples per pixel are done
  bool paused = false;
  // Requested octree; the shown one changes when its build finishes.
  double resolution = 0.02;  // leaf edge, world units
  Fill fill = Fill::Shell;
  VolumeChoices volume;
  bool wireframe = false;
  WireframeStyle wire;
  bool screenshot_with_panel = false;
  bool show_help = false;
  Aov aov = Aov::Beauty;  // what the image shows: the path-traced image, or an AOV (colour map)
  LayoutChoice layout;    // panel width, collapsed, UI hidden
};

struct OctreeInfo {
  bool present = false;
  double resolution = 0;
  Fill fill = Fill::Shell;
  uint32_t depth = 0, nodes = 0, leaves = 0;
  size_t bytes = 0;
  double build_seconds = 0;
  bool coverage = false;  // built with the per-leaf coverage
  bool volume = false;    // of a volume model (its interpolation below)
  Interpolation interpolation = Interpolation::Box;
};

struct PanelInfo {
  std::string model;
  bool volume_model = false;  // the loaded model is a volume (.vdb, .nvdb)
  std::string backend, device, display_path, renderer_note;
  std::string gl_renderer;  // GL_RENDERER of the window's context
  uint32_t spp_done = 0;
  bool rendering = false;                   // a pass ran this frame
  int render_width = 0, render_height = 0;  // the renderer's frame (smaller while moving)
  int fb_width = 0, fb_height = 0;
  int image_width = 0, image_height = 0;  // the image's part of the window (full-size render)
  double ms_per_frame = 0;                // UI frame, work only (waiting for events not counted)
  double pass_ms = 0;                     // the last render pass
  bool pass_running = false;              // a pass is in flight on the worker
  double samples_per_second = 0, light_cache_seconds = 0;
  double relmse_estimate = -1;  // from the image's own noise (app/noise_estimate.h); < 0: none
  std::string preview;          // "preview while moving: ..." while the camera moves, else empty
  OctreeInfo tree;
  bool building = false;
  std::string build_stage;
  float build_progress = 0;
  std::string build_error;         // the last refused or failed build / load
  double finest_resolution = 1.0;  // finest that fits the budget for the chosen fill
  double max_octree_mb = 0;
  size_t wire_boxes = 0;  // boxes the overlay draws in this view
  int wire_level = -1;    // their level (0 = root), -1 for every level
  std::string wire_note;
  // What a background worker reports beyond the octree build (the light cache, say): one short
  // phrase with its progress, empty when idle. Shown in the status line.
  std::string background_status;
  ValueRange aov_range;  // the value range of the AOV image shown (the legend)
  bool aov_shown = false;
  std::string screenshot_message;  // path written, or why not
  std::string error;               // last exception caught at the frame boundary
  FileInfo file;                   // the File section (app/viewer_core/file_section.h)
  // An edited resolution or fill whose build is forecast to be expensive, waiting for the user:
  // the question in words (empty: none waiting). app/viewer_core/viewer_model.h, BuildForecast.
  std::string confirm_build;
};

struct PanelActions {
  bool rebuild = false;  // resolution or fill edited (apply when it differs from the tree)
  bool screenshot = false;
  bool reset_camera = false;
  bool frame_model = false;
  bool dismiss_error = false;
  bool build_confirmed = false;  // the waiting expensive build: build it
  bool build_declined = false;   // ... or keep the shown octree (and its settings)
  FileActions file;              // the File section's
};

// The views the image can show for this scene: optical depth only with the physical medium.
inline std::vector<Aov> viewable_aovs(const Scene& scene) {
  std::vector<Aov> v{Aov::Beauty, Aov::Count, Aov::Transmittance};
  if (scene.model == CloudModel::Physical) v.push_back(Aov::OpticalDepth);
  return v;
}
// The view after `current` in viewable_aovs (the V key), back to beauty after the last; a view
// the scene cannot show (optical depth after a switch to the opacity model) goes to beauty.
inline Aov next_aov(const Scene& scene, Aov current) {
  const std::vector<Aov> v = viewable_aovs(scene);
  for (size_t i = 0; i < v.size(); ++i)
    if (v[i] == current) return v[(i + 1) % v.size()];
  return Aov::Beauty;
}

}  // namespace oc
