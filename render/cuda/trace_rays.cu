#include "octree/cuda/device_buffer.h"
#include "octree/cuda/launch.cuh"
#include "render/cuda/trace_rays.h"

namespace oc {

namespace {

struct RecordVisitor {
  TraceHit* out;
  uint32_t max_hits;
  uint32_t count = 0;
  OC_HD bool operator()(uint32_t leaf, float t0, float t1, const uint32_t*) {
    if (count < max_hits) out[count] = TraceHit{leaf, t0, t1};
    ++count;
    return true;
  }
};

template <class RayType>
struct TraceKernel {
  OctreeView tree;
  const RayType* rays;
  const float* tmin;
  const float* tmax;
  uint32_t max_hits;
  TraceHit* hits;
  uint32_t* counts;
  uint32_t* steps;
  OC_HD void operator()(uint32_t i) const {
    RecordVisitor v{hits + size_t(i) * max_hits, max_hits};
    const TraversalResult r = traverse(tree, rays[i], tmin[i], tmax[i], v);
    counts[i] = v.count;
    steps[i] = r.steps;
  }
};

template <class RayType>
void trace_rays(const Octree& tree, const std::vector<RayType>& rays,
                const std::vector<float>& tmin, const std::vector<float>& tmax, uint32_t max_hits,
                std::vector<TraceHit>& hits, std::vector<uint32_t>& counts,
                std::vector<uint32_t>& steps) {
  OC_CHECK_EQ(rays.size(), tmin.size());
  OC_CHECK_EQ(rays.size(), tmax.size());
  DeviceBuffer<OctreeBrick> d_upper;
  DeviceBuffer<OctreeBrick> d_bricks;
  DeviceBuffer<RayType> d_rays;
  DeviceBuffer<float> d_tmin, d_tmax;
  DeviceBuffer<TraceHit> d_hits;
  DeviceBuffer<uint32_t> d_counts, d_steps;
  if (!tree.upper64.empty())
    d_upper.upload(tree.upper64.data(), tree.upper64.size(), "the octree's upper levels");
  d_bricks.upload(tree.bricks.data(), tree.bricks.size(), "octree bricks");
  d_rays.upload(rays.data(), rays.size(), "rays");
  d_tmin.upload(tmin.data(), tmin.size(), "tmin");
  d_tmax.upload(tmax.data(), tmax.size(), "tmax");
  d_hits.resize(rays.size() * max_hits, "hits");
  d_counts.resize(rays.size(), "counts");
  d_steps.resize(rays.size(), "steps");
  TraceKernel<RayType> k{
      OctreeView{tree.header, nullptr, d_bricks.get(), tree.brick_base, d_upper.get()},
      d_rays.get(),
      d_tmin.get(),
      d_tmax.get(),
      max_hits,
      d_hits.get(),
      d_counts.get(),
      d_steps.get()};
  cuda_parallel_for(uint32_t(rays.size()), k, 128, nullptr, "trace rays");
  CUDA_CHECK(cudaDeviceSynchronize());
  hits.resize(rays.size() * max_hits);
  counts.resize(rays.size());
  steps.resize(rays.size());
  CUDA_CHECK(cudaMemcpy(hits.data(), d_hits.get(), hits.size() * sizeof(TraceHit),
                        cudaMemcpyDeviceToHost));
  CUDA_CHECK(cudaMemcpy(counts.data(), d_counts.get(), counts.size() * sizeof(uint32_t),
                        cudaMemcpyDeviceToHost));
  CUDA_CHECK(cudaMemcpy(steps.data(), d_steps.get(), steps.size() * sizeof(uint32_t),
                        cudaMemcpyDeviceToHost));
}

}  // namespace

void cuda_trace_rays(const Octree& tree, const std::vector<Ray>& rays,
                     const std::vector<float>& tmin, const std::vector<float>& tmax,
                     uint32_t max_hits, std::vector<TraceHit>& hits, std::vector<uint32_t>& counts,
                     std::vector<uint32_t>& steps) {
  trace_rays(tree, rays, tmin, tmax, max_hits, hits, counts, steps);
}

void cuda_trace_rays(const Octree& tree, const std::vector<RayD>& rays,
                     const std::vector<float>& tmin, const std::vector<float>& tmax,
                     uint32_t max_hits, std::vector<TraceHit>& hits, std::vector<uint32_t>& counts,
                     std::vector<uint32_t>& steps) {
  trace_rays(tree, rays, tmin, tmax, max_hits, hits, counts, steps);
}

}  // namespace oc
