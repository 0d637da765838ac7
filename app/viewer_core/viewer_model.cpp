#include "app/viewer_core/viewer_model.h"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace oc {

ViewerModel::ViewerModel(std::string start_model, double max_octree_mb, double max_memory_mb)
    : start_model_(std::move(start_model)),
      max_octree_mb_(max_octree_mb),
      max_memory_mb_(max_memory_mb) {}

void ViewerModel::request_build(const std::string& model_path, const ViewSettings& settings) {
  BuildRequest r;
  if (!model_path.empty()) loading_path_ = model_path;
  r.model_path = model_path;
  r.mesh = mesh_;
  r.resolution = settings.resolution;
  r.fill = settings.fill;
  r.volume = settings.volume;
  r.coverage = needs_coverage(settings.scene);
  r.max_octree_mb = max_octree_mb_;
  r.max_memory_mb = max_memory_mb_;
  r.gpu_build = gpu_build_;
  // A volume just opened is shown at its own voxel size first.
  r.resolution_from_grid = !model_path.empty() && is_volume_path(model_path);
  builder_.start(std::move(r));
}

void ViewerModel::load(const std::string& path, const ViewSettings& settings) {
  request_build(path, settings);
}

void ViewerModel::rebuild(const ViewSettings& settings) {
  if (!mesh_) {
    // No model yet (the start model failed): try it again with the new settings.
    if (!builder_.busy()) request_build(model_path(), settings);
    return;
  }
  // Nothing to do when the shown octree already has these settings (a click that changes
  // nothing); a running build for other settings is replaced by one for these.
  if (has_octree() && !builder_.busy() && settings.resolution == tree_info_.resolution &&
      settings.fill == tree_info_.fill && same_interpolation(settings) &&
      (tree_info_.coverage || !needs_coverage(settings.scene)))
    return;
  // A model still loading is loaded with the new settings, not dropped for the old mesh.
  request_build(loading_path_, settings);
}

void ViewerModel::keep_mesh(const BuildResult& r) {
  mesh_ = r.mesh;
  model_path_ = r.model_path;
  finest_shell_ = r.finest_shell;
  finest_solid_ = r.finest_solid;
}

ViewerModel::Change ViewerModel::poll(ViewSettings& settings, OctreeSink& sink) {
  std::optional<BuildResult> r = builder_.poll();
  if (!r) return Change::None;
  if (r->model_path == loading_path_) loading_path_.clear();
  const bool start = start_pending_;
  start_pending_ = false;
  if (!r->tree) {
    if (!r->loaded_mesh) failed_path_ = r->model_path.empty() ? start_model_ : r->model_path;
    // Name the dropped file unless the message does already (the loaders' messages do).
    build_error_ = r->error;
    if (!r->model_path.empty() && r->error.find(r->model_path) == std::string::npos)
      build_error_ = r->model_path + ": " + r->error;
    if (start) {
      start_error_ = build_error_;
      std::cerr << "octocloud: " << build_error_ << "\n";
      // The mesh is fine, only its octree was refused: keep it for retries.
      if (r->loaded_mesh) keep_mesh(*r);
    }
    // The panel shows what is rendered: the shown octree's settings.
    if (has_octree()) {
      settings.resolution = tree_info_.resolution;
      settings.fill = tree_info_.fill;
      if (tree_info_.volume) settings.volume.interpolation = tree_info_.interpolation;
    }
    return Change::Refused;
  }
  const Octree& tree = *r->tree;
  tree_info_ =
      OctreeInfo{true,
                 tree.header.resolution,
                 tree.fill,
                 tree.header.depth,
                 tree.header.node_count,
                 tree.header.leaf_count,
                 tree.bytes(),
                 tree.build_seconds,
                 !tree.coverage.empty(),
                 !tree.density.empty(),
                 tree.density_corners.empty() ? Interpolation::Box : Interpolation::Linear};
  wire_ = r->wire;
  model_lo_ = wire_->bounds_lo;
  model_hi_ = wire_->bounds_hi;
  if (r->loaded_mesh) keep_mesh(*r);
  failed_path_.clear();
  settings.resolution = tree.header.resolution;
  settings.fill = tree.fill;
  if (tree_info_.volume) settings.volume.interpolation = tree_info_.interpolation;
  build_error_.clear();
  if (start) start_error_.clear();
  sink.show_octree(r->tree);
  return r->loaded_mesh ? Change::Model : Change::Octree;
}

std::shared_ptr<const Octree> empty_scene_octree() {
  // A one-voxel volume built as any volume is, then made empty: density 0 keeps all the light in
  // the report's model ((1 - alpha)^0) and has no extinction in the physical one.
  auto grid = std::make_shared<DensityGrid>();
  grid->name = "empty";
  grid->voxels.push_back({0, 0, 0});
  grid->values.push_back(1.0f);
  Mesh m;
  m.source = "no model";
  m.grid = grid;
  BuildOptions o;
  o.resolution_from_grid = true;
  auto tree = std::make_shared<Octree>(build_octree(m, o));
  for (float& d : tree->density) d = 0.0f;
  return tree;
}

bool ViewerModel::same_interpolation(const ViewSettings& settings) const {
  // A mesh's octree has no interpolation: any choice is the shown one.
  return !(mesh_ && mesh_->grid) || settings.volume.interpolation == tree_info_.interpolation;
}

void ViewerModel::fill_panel(PanelInfo& p, const ViewSettings& settings) const {
  p.model = model_path();
  p.volume_model = mesh_ && mesh_->grid;
  p.tree = tree_info_;
  p.building = builder_.busy();
  p.build_stage = builder_.stage();
  p.build_progress = builder_.progress();
  p.build_error = build_error_;
  p.finest_resolution = settings.fill == Fill::Solid ? finest_solid_ : finest_shell_;
  p.max_octree_mb = max_octree_mb_;
  if (wire_) p.wire_note = wire_->note;  // the boxes drawn: the viewer, which knows the view
}

}  // namespace oc

namespace oc {

std::string BuildForecast::question(double resolution, Fill fill) const {
  std::ostringstream s;
  s.precision(3);
  s << "Build the octree at r = " << resolution << " (" << fill_name(fill) << ")? Up to ";
  if (leaves >= 1000000)
    s << double(leaves) / 1e6 << " M";
  else
    s << leaves;
  s << " leaves, up to " << std::fixed << std::setprecision(2) << double(bytes) / 1073741824.0
    << " GiB while it builds";
  if (seconds >= 0)
    s << ", up to about " << std::setprecision(seconds < 10 ? 1 : 0) << seconds << " s";
  s << ". The shown octree stays until the new one is done.";
  return s.str();
}

std::optional<BuildForecast> ViewerModel::forecast(const ViewSettings& settings) const {
  if (!mesh_) return std::nullopt;
  if (tree_info_.present && settings.resolution == tree_info_.resolution &&
      settings.fill == tree_info_.fill && same_interpolation(settings))
    return std::nullopt;
  const bool volume = mesh_->grid != nullptr;
  if (forecast_mesh_ != mesh_) {
    forecast_nm_ = volume ? NormalizedMesh{} : normalize_mesh(*mesh_);
    if (volume) {
      try {
        forecast_grid_ =
            grid_frame(*mesh_, settings.volume.density_cutoff, settings.volume.keep_units);
      } catch (const Error&) {
        return std::nullopt;  // nothing to build from: the build says why
      }
    }
    forecast_mesh_ = mesh_;
  }
  BuildOptions o;
  o.resolution = settings.resolution;
  o.fill = settings.fill;
  o.interpolation = settings.volume.interpolation;
  o.max_octree_mb = max_octree_mb_;
  OctreeEstimate e;
  try {
    if (volume) {
      e = estimate_grid_octree(forecast_grid_, grid_resolution(forecast_grid_, o), o.interpolation);
    } else {
      e = estimate_octree(forecast_nm_, o);
    }
  } catch (const Error&) {
    return std::nullopt;  // an invalid resolution: the build says why
  }
  if (double(e.bytes) > max_octree_mb_ * 1048576.0) return std::nullopt;  // the build refuses it
  BuildForecast f;
  f.leaves = e.leaves;
  f.bytes = e.bytes;
  // The time at the shown build's rate when that build was big enough to measure one (its
  // fixed costs dominate a small one), else at 2.5 M leaves a second (the CPU builder on the
  // 2-core machine: 55 M leaves of the bunny in 21 s). The leaves are the estimate's upper bound,
  // so is the time, roughly.
  double rate = 2.5e6;
  if (tree_info_.present && tree_info_.leaves > 100000 && tree_info_.build_seconds > 0)
    rate = double(tree_info_.leaves) / tree_info_.build_seconds;
  f.seconds = double(f.leaves) / rate;
  return f;
}

}  // namespace oc
