// CPU backend: the reference implementation. The shared renderer (render/backend_renderer.h)
// over host memory, its kernels run by TBB's parallel_for.
#include "render/backend_renderer.h"
#include "render/cpu_device.h"

namespace oc {

std::unique_ptr<Renderer> make_cpu_renderer() {
  return std::make_unique<BackendRenderer<CpuDevice, BackendFilm<CpuDevice, Film>>>();
}

}  // namespace oc
