// The CPU executor (octree/host_exec.h).
#include "octree/host_exec.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <utility>

namespace oc {

void HostExec::parallel_ranges(uint32_t n, const std::function<void(uint32_t, uint32_t)>& f) {
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n, 64),
                    [&](const tbb::blocked_range<uint32_t>& r) { f(r.begin(), r.end()); });
}

void HostExec::parallel_chunks(uint32_t n, uint32_t chunk,
                               const std::function<void(uint32_t, uint32_t)>& f) {
  tbb::parallel_for(
      tbb::blocked_range<uint32_t>(0, n, chunk),
      [&](const tbb::blocked_range<uint32_t>& r) { f(r.begin(), r.end()); },
      tbb::simple_partitioner());
}

void HostExec::sort_keys(Buffer<uint64_t>& keys, uint32_t n, int) {
  tbb::parallel_sort(keys.get(), keys.get() + n);
}

// Stable by key: sorted by (key, original index), then the values follow.
void HostExec::sort_pairs(Buffer<uint64_t>& keys, Buffer<uint64_t>& values, uint32_t n, int) {
  std::vector<std::pair<uint64_t, uint32_t>> order(n);
  uint64_t* k = keys.get();
  uint64_t* v = values.get();
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t i) { order[i] = {k[i], i}; });
  tbb::parallel_sort(order.begin(), order.end());
  std::vector<uint64_t> moved(n);
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t i) { moved[i] = v[order[i].second]; });
  tbb::parallel_for(uint32_t(0), n, [&](uint32_t i) {
    k[i] = order[i].first;
    v[i] = moved[i];
  });
}

}  // namespace oc
