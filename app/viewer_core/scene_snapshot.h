// The hand-off from the viewer to batch renders: what the viewer shows as a RenderJob that
// `octocloud render --scene FILE` reproduces (the same image at the same spp and seed), the scene
// file written for it, and the equivalent command. GL-free, UI thread only.
#pragma once

#include <cstdint>
#include <ctime>
#include <string>

#include "app/render_job.h"
#include "app/viewer_core/volume_choices.h"

namespace oc {

// Everything the shown image depends on (world units; the model's path as given or absolute).
struct ShownView {
  std::string model;
  double resolution = 0.02;  // the shown octree's leaf edge (the double --res parses)
  Fill fill = Fill::Shell;
  VolumeChoices volume;  // a volume model's build choices (the shown octree's interpolation)
  Scene scene;
  Camera camera;        // the camera of the shown image
  FrameSettings frame;  // seed, jitter, AOV; width and height are the full framebuffer's
  uint32_t spp = 64;    // the viewer's target spp
  float exposure = 1.0f;
};

// The job that renders the shown view: the light cache kept where the view uses it (the CLI would
// otherwise switch a costly cache to shadow rays: the same expectation, other noise).
RenderJob shown_job(const ShownView& view);

// Writes scene_json(job) into dir (the current folder when empty), named
// octocloud-YYYYmmdd-HHMMSS-<spp>spp.json (-2, -3 ... when taken); returns the path written.
// Throws oc::Error naming the path when it cannot be written.
std::string save_scene_file(const std::string& dir, const RenderJob& job, std::time_t when);

// Where quitting with unsaved samples writes the view's scene: $XDG_STATE_HOME/octocloud/
// recovery-scene.json, else $HOME/.local/state/octocloud/recovery-scene.json; "" without either.
std::string recovery_scene_path();

// `octocloud render --scene SCENE --spp N --out OUT` with this executable's absolute path and the
// scene's absolute path (shell-quoted): the command that reproduces the saved view.
std::string reproduce_command(const std::string& scene_path, const RenderJob& job,
                              const std::string& out);

}  // namespace oc
