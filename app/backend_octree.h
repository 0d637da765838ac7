// The octree a renderer draws, built where the renderer is: on the GPU (the pipeline of
// octree/build_pipeline.h, octree/cuda/octree_build_cuda.h) and left in device memory when the
// renderer is the CUDA backend (the default since its GPU proof; OC_OCTREE_BUILD=cpu asks for the
// CPU builder: backend_octree.cpp, kGpuBuildByDefault), on the CPU (octree/build.cpp, the
// reference) otherwise or when the GPU build fails (the note says why). One routine
// (OctreeBuildSession::build) and one result type (an Octree, its device arrays attached as
// Octree::device) for the CLI and the viewer. Host only.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "mesh/mesh.h"
#include "octree/build.h"
#include "octree/octree.h"
#include "render/renderer.h"

namespace oc {

// Where a build should run and what it must leave in host memory.
struct BuildPlace {
  bool gpu = false;  // the GPU build where usable (OC_OCTREE_BUILD=cpu overrides)
  // Also the arrays in host memory (the viewer's wireframe, stats and exports; a split render's
  // content hash). False: a GPU build leaves only the header and counts on the host.
  bool host_copy = true;
  // The CPU builder's estimate and refusal before the GPU allocates anything (the CLI, which
  // reports the estimate); false: the steps charge their memory as they go, and a refusal gives
  // the CPU builder's message (the viewer's rebuilds, where the estimate is most of the time).
  bool estimate_first = false;
};

// Octrees built one after another (one thread uses a session): the mesh is uploaded to the
// device once per mesh, and a device that cannot build is not tried again.
class OctreeBuildSession {
 public:
  OctreeBuildSession();
  ~OctreeBuildSession();
  OctreeBuildSession(const OctreeBuildSession&) = delete;
  OctreeBuildSession& operator=(const OctreeBuildSession&) = delete;
  // Throws oc::Error as build_octree does (a cancel, a budget refusal); a GPU failure of any
  // other kind falls back to the CPU builder. `note` (may be null): where it was built and why.
  Octree build(const std::shared_ptr<const Mesh>& mesh, const BuildOptions& opt,
               const BuildPlace& place, std::string* note);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A build for `renderer` (the GPU build when it is the CUDA backend and the GPU build is asked
// for; host arrays too when `host_arrays`, as a split render's hash needs), in one session.
Octree build_octree_for(const Renderer& renderer, const Mesh& mesh, const BuildOptions& opt,
                        bool host_arrays, std::string* note);

// The node array's and the coverage's bytes, where the arrays are (host or device).
size_t octree_node_bytes(const Octree& tree);
size_t octree_coverage_bytes(const Octree& tree);

}  // namespace oc
