// Loads meshes and builds octrees off the UI thread (one worker std::thread). A new request
// cancels the running one through BuildOptions::cancel; only the latest request's result is
// delivered. The UI thread polls; nothing here touches GL or the renderer. Host memory only.
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "app/backend_octree.h"
#include "app/viewer_core/volume_choices.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "mesh/mesh.h"
#include "octree/build.h"

namespace oc {

struct BuildRequest {
  std::string model_path;            // load this mesh first when non-empty ...
  std::shared_ptr<const Mesh> mesh;  // ... else build from this one
  double resolution = 0.02;          // leaf edge, world units
  Fill fill = Fill::Shell;
  bool coverage = false;  // also the per-leaf coverage (the physical medium's coverage density)
  double max_octree_mb = 4096;
  double max_memory_mb = 0;          // total budget for the mesh and the octree (0: the default)
  size_t max_wire_boxes = 4u << 20;  // cap for the wireframe's boxes (16 bytes each)
  // Build on the GPU (the CUDA renderer draws it): app/backend_octree.h, the CPU as fallback.
  bool gpu_build = false;
  // A volume model (.vdb, .nvdb): build at the grid's own voxel size (a model just loaded), and
  // which grid to read (empty: 'density', else the only float grid).
  bool resolution_from_grid = false;
  VolumeChoices volume;  // grid, cutoff, units, interpolation (app/viewer_core/volume_choices.h)
};

struct BuildResult {
  uint64_t id = 0;                   // as returned by start()
  std::string error;                 // empty on success
  bool loaded_mesh = false;          // the request loaded a new mesh (model_path)
  std::string model_path;            // the request's model_path
  std::shared_ptr<const Mesh> mesh;  // the mesh built from (also set when only the build failed)
  double finest_shell = 1.0, finest_solid = 1.0;  // budget limits, set when loaded_mesh
  std::shared_ptr<const Octree> tree;             // null on error
  std::shared_ptr<const WireframeBoxes> wire;
  double seconds = 0.0;    // load + build, wall clock
  std::string build_note;  // where the octree was built ("built on the GPU", ...)
};

class OctreeBuilderThread {
 public:
  OctreeBuilderThread();
  ~OctreeBuilderThread();  // cancels the running request and joins
  OctreeBuilderThread(const OctreeBuilderThread&) = delete;
  OctreeBuilderThread& operator=(const OctreeBuilderThread&) = delete;

  // Queues a request (replacing a queued one, cancelling a running one); returns its id.
  uint64_t start(BuildRequest request);
  // The result of the latest request once it is done (delivered once), else nothing.
  std::optional<BuildResult> poll();
  // True from start() until the latest request's result is polled.
  bool busy() const;
  float progress() const { return progress_.load(); }  // 0..1 of the running stage
  std::string stage() const;                           // "loading mesh", "building octree", ...

 private:
  void run();
  BuildResult execute(const BuildRequest& r, uint64_t id);

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<BuildRequest> pending_;
  uint64_t pending_id_ = 0, latest_id_ = 0;
  std::optional<BuildResult> done_;
  bool quit_ = false;
  std::string stage_;
  std::atomic<bool> cancel_{false};
  std::atomic<float> progress_{0.0f};
  OctreeBuildSession session_;  // used by the worker only
  std::thread worker_;          // last member: starts after the others exist
};

}  // namespace oc
