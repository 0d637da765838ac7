// The viewer's model side: the mesh shown and where it came from, octree builds on the builder
// thread, the finest resolutions the memory budget allows, and the shown octree's figures and
// wireframe boxes. No GL and no renderer: a finished octree goes to an OctreeSink (the render
// side, app/viewer/viewer_render.h), the one way an octree reaches the renderer. UI thread only.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "app/viewer_core/octree_builder_thread.h"
#include "app/viewer_core/view_settings.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "octree/build_grid.h"

namespace oc {

class OctreeSink {
 public:
  virtual ~OctreeSink() = default;
  // Render this finished octree from now on (accumulation restarts).
  virtual void show_octree(std::shared_ptr<const Octree> tree) = 0;
};

// What a build at other settings would cost, before it runs: the octree estimate's upper bounds
// of the leaves and of the build's memory, and the time at the shown build's rate (or a measured
// default). An edit forecast over either limit waits for a confirmation instead of building.
struct BuildForecast {
  uint64_t leaves = 0;  // upper bound of the leaves
  uint64_t bytes = 0;   // upper bound of the build's peak memory
  double seconds = -1;  // build time at the leaves' bound; < 0: unknown
  static constexpr double kConfirmBytes = 1024.0 * 1048576.0;  // 1 GiB
  static constexpr double kConfirmSeconds = 3.0;
  bool needs_confirmation() const {
    return double(bytes) > kConfirmBytes || seconds > kConfirmSeconds;
  }
  // "Build the octree at r = ... (fill)? Up to N leaves, up to M GiB ..., up to about T s."
  std::string question(double resolution, Fill fill) const;
};

// The octree the image shows while no model is (a bad or missing start model): one leaf of
// density 0, so the sky, the ground and the light render and nothing of a cloud.
std::shared_ptr<const Octree> empty_scene_octree();

class ViewerModel {
 public:
  // start_model: the model to load first (load() it); max_octree_mb: the octree's budget;
  // max_memory_mb: the budget of mesh and octree together (--max-memory-mb; 0: the default).
  ViewerModel(std::string start_model, double max_octree_mb, double max_memory_mb = 0);

  // Loads a model file (the start model, a dropped file) and builds it at the settings'
  // resolution and fill; until the result arrives the shown octree stays.
  void load(const std::string& path, const ViewSettings& settings);
  // The panel's resolution or fill was edited: builds when they differ from the shown octree's
  // (a running build for other settings is replaced; a model still loading loads with these).
  void rebuild(const ViewSettings& settings);

  enum class Change { None, Refused, Octree, Model };
  // Takes a finished build, if any. A new octree goes to `sink` (Octree; Model when it came with
  // a new mesh); a refused or failed one keeps the shown octree and sets error(). Either way the
  // settings' resolution and fill become the shown octree's.
  Change poll(ViewSettings& settings, OctreeSink& sink);

  // Builds that follow run on the GPU (the renderer is the CUDA backend), the CPU as fallback.
  void set_gpu_build(bool on) { gpu_build_ = on; }

  bool has_octree() const { return tree_info_.present; }
  // The shown octree's boxes (null before the first octree) and its leaves' bounds (world units).
  const WireframeBoxes* wire() const { return wire_.get(); }
  const Vec3d& bounds_lo() const { return model_lo_; }
  const Vec3d& bounds_hi() const { return model_hi_; }
  // The model shown (or the start model until one is).
  const std::string& model_path() const { return model_path_.empty() ? start_model_ : model_path_; }
  // The model file whose last load failed (not a refused octree of a loaded mesh); empty after a
  // model loads.
  const std::string& failed_path() const { return failed_path_; }
  // The start model's first result has not arrived; once it has, its error (empty when shown).
  bool start_pending() const { return start_pending_; }
  const std::string& start_error() const { return start_error_; }
  bool building() const { return builder_.busy(); }
  // The cost of building at these settings (none without a loaded mesh, or at the shown octree's
  // resolution and fill). Normalises the mesh the first time (one pass over the vertices).
  std::optional<BuildForecast> forecast(const ViewSettings& settings) const;
  // The shown octree's resolution and fill (to go back to when a build is declined).
  double shown_resolution() const { return tree_info_.resolution; }
  Fill shown_fill() const { return tree_info_.fill; }
  Interpolation shown_interpolation() const { return tree_info_.interpolation; }
  // The octree, build, budget and wireframe figures of the panel.
  void fill_panel(PanelInfo& p, const ViewSettings& settings) const;

 private:
  void request_build(const std::string& model_path, const ViewSettings& settings);
  void keep_mesh(const BuildResult& r);
  // The settings' interpolation is the shown octree's (always, for a mesh's).
  bool same_interpolation(const ViewSettings& settings) const;

  std::string start_model_;
  double max_octree_mb_;
  double max_memory_mb_;
  bool gpu_build_ = false;
  OctreeBuilderThread builder_;
  std::shared_ptr<const Mesh> mesh_;
  std::string model_path_;
  std::string loading_path_;  // a model file being loaded, until its result arrives
  double finest_shell_ = 1.0, finest_solid_ = 1.0;
  OctreeInfo tree_info_;
  std::shared_ptr<const WireframeBoxes> wire_;
  Vec3d model_lo_{-0.5, -0.5, -0.5}, model_hi_{0.5, 0.5, 0.5};  // leaf bounds, world units
  bool start_pending_ = true;  // the first build (the start model) has not finished
  std::string start_error_;
  std::string build_error_;  // the last refused or failed build or load
  std::string failed_path_;  // the model file that failed to load, see failed_path()
  // forecast()'s normalised mesh, or a volume's frame, made once for mesh_ (UI thread only, hence
  // no lock).
  mutable std::shared_ptr<const Mesh> forecast_mesh_;
  mutable NormalizedMesh forecast_nm_;
  mutable GridFrame forecast_grid_;
};

}  // namespace oc
