#include "app/viewer_core/octree_builder_thread.h"

#include <algorithm>
#include <chrono>

#include "app/render_plan.h"
#include "base/check.h"
#include "octree/build_grid.h"
#include "octree/resolution_budget.h"

namespace oc {

namespace {
// The octree's share: --max-octree-mb, or what the total budget leaves after the mesh and its
// normalised copy, whichever is smaller (at least 1 MiB, so the refusal names a resolution).
// The same split of the budget as `octocloud render` (app/render_plan.h), less the image buffers
// (the window's film is small beside the octrees a budget decides about).
double octree_budget_mb(const BuildRequest& r, double memory_mb, const Mesh& mesh) {
  return std::max(1.0, octree_share_mb(r.max_octree_mb, memory_mb, mesh_budget_bytes(mesh), 0));
}
}  // namespace

OctreeBuilderThread::OctreeBuilderThread() : worker_([this] { run(); }) {}

OctreeBuilderThread::~OctreeBuilderThread() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
    pending_.reset();
    cancel_ = true;
  }
  wake_.notify_all();
  worker_.join();
}

uint64_t OctreeBuilderThread::start(BuildRequest request) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_ = std::move(request);
  pending_id_ = ++latest_id_;
  done_.reset();   // an older result is superseded
  cancel_ = true;  // the running build (if any) gives up at its next check
  wake_.notify_all();
  return pending_id_;
}

std::optional<BuildResult> OctreeBuilderThread::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!done_ || done_->id != latest_id_) return std::nullopt;
  std::optional<BuildResult> r = std::move(done_);
  done_.reset();
  return r;
}

bool OctreeBuilderThread::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_.has_value() || stage_ != "" || (done_ && done_->id == latest_id_);
}

std::string OctreeBuilderThread::stage() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_ ? std::string("queued") : stage_;
}

void OctreeBuilderThread::run() {
  for (;;) {
    BuildRequest request;
    uint64_t id = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return quit_ || pending_.has_value(); });
      if (quit_) return;
      request = std::move(*pending_);
      pending_.reset();
      id = pending_id_;
      cancel_ = false;  // under the lock: a start() after this point cancels this request
      stage_ = "starting";
    }
    progress_ = 0.0f;
    BuildResult result = execute(request, id);
    std::lock_guard<std::mutex> lock(mutex_);
    stage_.clear();
    if (id == latest_id_) done_ = std::move(result);  // else superseded: dropped
  }
}

BuildResult OctreeBuilderThread::execute(const BuildRequest& r, uint64_t id) {
  const auto t0 = std::chrono::steady_clock::now();
  auto set_stage = [&](const char* s) {
    std::lock_guard<std::mutex> lock(mutex_);
    stage_ = s;
    progress_ = 0.0f;
  };
  BuildResult out;
  out.id = id;
  const double memory_mb = r.max_memory_mb > 0 ? r.max_memory_mb : default_max_memory_mb();
  out.model_path = r.model_path;
  try {
    if (!r.model_path.empty()) {
      set_stage("loading mesh");
      // Never blocks on a FIFO or a device (refused at once) and never reads or allocates past
      // the memory budget: a bad drop leaves the old model rendering, its message shown.
      out.mesh = std::make_shared<const Mesh>(load_mesh(
          r.model_path, read_limits_for_budget(memory_mb), GridSelection{r.volume.grid_name}));
      out.loaded_mesh = true;
      if (out.mesh->grid) {
        // A volume's finest leaf is its voxel (octree/build_grid.h): the slider stops there.
        out.finest_shell = out.finest_solid =
            grid_frame(*out.mesh, r.volume.density_cutoff, r.volume.keep_units).voxel_world;
      } else {
        set_stage("finding the finest resolution within the budget");
        const NormalizedMesh nm = normalize_mesh(*out.mesh);
        const double octree_mb = octree_budget_mb(r, memory_mb, *out.mesh);
        out.finest_shell = finest_resolution_within_budget(nm, Fill::Shell, octree_mb);
        progress_ = 0.5f;
        out.finest_solid = finest_resolution_within_budget(nm, Fill::Solid, octree_mb);
      }
    } else {
      out.mesh = r.mesh;
    }
    OC_CHECK(out.mesh != nullptr);
    set_stage("building octree");
    BuildOptions options;
    options.resolution = r.resolution;
    options.fill = r.fill;
    options.coverage = r.coverage;
    options.resolution_from_grid = r.resolution_from_grid && out.loaded_mesh;
    apply_volume_choices(r.volume, options);
    options.max_octree_mb = octree_budget_mb(r, memory_mb, *out.mesh);
    if (options.max_octree_mb < r.max_octree_mb)
      options.budget_note = "what --max-memory-mb leaves after the mesh";
    options.cancel = &cancel_;
    options.progress = [this](float f) { progress_ = f; };
    auto tree = std::make_shared<Octree>(
        session_.build(out.mesh, options, BuildPlace{r.gpu_build, true, false}, &out.build_note));
    set_stage("building the wireframe");
    out.wire =
        std::make_shared<const WireframeBoxes>(make_wireframe_boxes(*tree, r.max_wire_boxes));
    out.tree = std::move(tree);
  } catch (const std::bad_alloc&) {
    out.error = "out of memory while building the octree";
    out.tree.reset();
  } catch (const std::exception& e) {
    out.error = e.what();
    out.tree.reset();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace oc
