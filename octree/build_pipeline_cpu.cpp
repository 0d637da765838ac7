// The octree pipeline on the CPU executor (octree/build_pipeline_cpu.h).
#include "octree/build_pipeline_cpu.h"

#include <chrono>

namespace oc {

Octree build_octree_pipeline_cpu(const Mesh& mesh, const BuildOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  HostExec ex;
  PipelineMesh<HostExec> pm;
  pm.upload(ex, mesh);
  const PipelineOctree<HostExec> t = build_octree_pipeline(ex, pm, mesh, opt);
  Octree o = download_octree(ex, t);
  o.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

}  // namespace oc
