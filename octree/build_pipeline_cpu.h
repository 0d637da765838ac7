// The octree pipeline (octree/build_pipeline.h) on the CPU executor (octree/host_exec.h: host
// memory, TBB's parallel-for and parallel sorts, sequential scans). Runs here what the CUDA
// executor runs on the GPU, so the CPU test proves the pipeline equal to the CPU builder byte for
// byte without a GPU.
#pragma once

#include "octree/build_pipeline.h"
#include "octree/host_exec.h"

namespace oc {

// The pipeline on the CPU into a host Octree (build_seconds set): the same result as
// build_octree(mesh, opt).
Octree build_octree_pipeline_cpu(const Mesh& mesh, const BuildOptions& opt);

}  // namespace oc
