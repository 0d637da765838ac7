// The octree built on the GPU: the pipeline of octree/build_pipeline.h run by the CUDA executor
// (launches and CUB's radix sort and scan over device memory). The mesh is uploaded once and
// rebuilt at any options; the result stays in device memory for the renderer
// (Renderer::set_device_octree), and is read back only where the host needs it (tests, the
// wireframe, exports). Equal to build_octree (octree/build.cpp) byte for byte. Host-callable;
// built only where nvcc was found (OC_HAVE_CUDA).
#pragma once

#include <cstdint>
#include <memory>

#include "mesh/mesh.h"
#include "octree/build.h"
#include "octree/octree.h"

namespace oc {

// A built octree's arrays in device memory (owned by the CudaOctreeBuilder that made them,
// valid until its next build or its destruction).
using DeviceOctreeArrays = OctreeArrays;

class CudaOctreeBuilder {
 public:
  // Throws oc::Error when no CUDA device is usable.
  CudaOctreeBuilder();
  ~CudaOctreeBuilder();
  CudaOctreeBuilder(const CudaOctreeBuilder&) = delete;
  CudaOctreeBuilder& operator=(const CudaOctreeBuilder&) = delete;

  // Uploads the mesh's vertices and triangles (validated) for the builds that follow.
  void set_mesh(const Mesh& mesh);
  // Builds on the device with `options` (budget, fill, coverage; cancel is checked between
  // steps). estimate_first: the CPU builder's estimate and refusal first (host work over the
  // mesh); false where the caller checked these options already, or relies on the steps' own
  // accounting. Throws oc::Error as build_octree does, or with the CUDA error; a step over the
  // budget names --max-octree-mb (or the GPU's free memory) and sets `over_budget` when given.
  // The previous result is released first.
  const DeviceOctreeArrays& build(const BuildOptions& options, bool estimate_first = true,
                                  bool* over_budget = nullptr);
  const DeviceOctreeArrays& result() const;
  // Seconds the last build took on the device (CUDA events around every step, estimate excluded).
  double last_build_seconds() const;
  // The last result in host memory (one copy of each array).
  Octree download() const;
  // Hands the last result over: its arrays, kept alive by the returned pointer (from any
  // thread); the builder holds none afterwards.
  std::shared_ptr<const OctreeArrays> take_result();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Whether a CUDA device of compute capability 9.0 or newer is usable (the renderer's rule).
bool cuda_build_available();

}  // namespace oc
