// The octree a renderer draws, built where the renderer is: on the GPU (the pipeline of
// octree/build_pipeline.h, render/cuda/octree_build_cuda.h) and left in device memory when the
// renderer is the CUDA backend and OC_OCTREE_BUILD=gpu asks for it (opt-in until the GPU build
// has passed its GPU tests on a GPU: backend_octree.cpp, kGpuBuildByDefault), on the CPU
// (octree/build.cpp, the reference) otherwise or when the GPU build fails (the note says why).
// Host only.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "mesh/mesh.h"
#include "octree/build.h"
#include "octree/octree.h"
#include "render/renderer.h"

namespace oc {

struct BackendOctree {
  // The CPU build; for a GPU build only its header, fill, frame and build_seconds (arrays empty:
  // they are in device memory, `arrays`).
  Octree tree;
  bool on_device = false;
  OctreeArrays arrays;          // on_device: the device arrays
  std::shared_ptr<void> owner;  // keeps the device arrays alive
  std::string note;             // where it was built, and why

  size_t bytes() const { return size_t(tree.header.node_count) * sizeof(OctreeNode); }
  size_t coverage_bytes() const {
    return on_device ? (arrays.coverage ? size_t(tree.header.leaf_count) : 0)
                     : tree.coverage_bytes();
  }
  // Gives the renderer the octree (a copy within the device for a GPU build).
  void install(Renderer& renderer) const;
};

// Builds for `renderer` (its backend chooses where; on the CPU when `host_arrays` asks for the
// arrays in host memory, as a split render's content hash does). Throws oc::Error as build_octree
// does; a budget refusal is the CPU builder's, before anything is allocated.
BackendOctree build_octree_for(const Renderer& renderer, const Mesh& mesh, const BuildOptions& opt,
                               bool host_arrays = false);

// Octrees for the viewer's builder thread (one thread uses a session): on the GPU when the
// renderer is the CUDA backend, the GPU build is asked for (as above) and it is possible, the mesh
// uploaded once per mesh; each result also in host memory for the wireframe, the stats and the
// exports, its device arrays attached (Octree::device) for the CUDA renderer. The CPU builder
// otherwise, or when the GPU build fails (the note says why).
class OctreeBuildSession {
 public:
  OctreeBuildSession();
  ~OctreeBuildSession();
  OctreeBuildSession(const OctreeBuildSession&) = delete;
  OctreeBuildSession& operator=(const OctreeBuildSession&) = delete;
  Octree build(const std::shared_ptr<const Mesh>& mesh, const BuildOptions& opt, bool on_gpu,
               std::string* note);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace oc
