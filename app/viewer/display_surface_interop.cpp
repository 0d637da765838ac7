// CUDA-GL interop display surface: a GL pixel buffer registered with CUDA once per size, mapped
// for each image so the CUDA renderer tone-maps into it (device memory), then copied by GL into the
// texture (GPU to GPU). Built only with CUDA; otherwise make_interop_surface says why not.
#include "app/viewer/display_surface.h"
#include "base/check.h"

#if defined(OC_HAVE_CUDA)
// glad's header (via display_surface.h) comes first and stops <GL/gl.h> from being included.
#include <cuda_gl_interop.h>
#include <cuda_runtime.h>

#include "app/viewer/gl_check.h"
#include "octree/cuda/cuda_check.h"
#endif

namespace oc {

#if defined(OC_HAVE_CUDA)

namespace {

class InteropSurface final : public DisplaySurface {
 public:
  InteropSurface() { GL_CHECK(glGenBuffers(1, &pbo_)); }
  ~InteropSurface() override {
    unregister();
    glDeleteBuffers(1, &pbo_);
  }

  std::string name() const override {
    return "CUDA-GL interop (tone map into a mapped pixel buffer, no CPU copy)";
  }

  void resize(int width, int height) override {
    OC_CHECK(width > 0 && height > 0);
    if (width == width_ && height == height_ && resource_) return;
    unregister();
    GL_CHECK(glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo_));
    GL_CHECK(glBufferData(GL_PIXEL_UNPACK_BUFFER, GLsizeiptr(width) * height * 4, nullptr,
                          GL_STREAM_DRAW));
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    const cudaError_t e =
        cudaGraphicsGLRegisterBuffer(&resource_, pbo_, cudaGraphicsRegisterFlagsWriteDiscard);
    if (e != cudaSuccess) {
      (void)cudaGetLastError();  // clear it so later CUDA calls do not report it again
      resource_ = nullptr;
      width_ = height_ = 0;
      cuda_fail(e, "cudaGraphicsGLRegisterBuffer", __FILE__, __LINE__);
    }
    allocate_texture(width, height);
  }

  Pixels map() override {
    OC_CHECK(resource_ != nullptr);
    CUDA_CHECK(cudaGraphicsMapResources(1, &resource_, 0));
    try {
      void* ptr = nullptr;
      size_t bytes = 0;
      CUDA_CHECK(cudaGraphicsResourceGetMappedPointer(&ptr, &bytes, resource_));
      OC_CHECK_GE(bytes, size_t(width_) * size_t(height_) * 4);
      return Pixels{static_cast<uint8_t*>(ptr), /*device=*/true};
    } catch (...) {
      cudaGraphicsUnmapResources(1, &resource_, 0);
      throw;
    }
  }

  void unmap(bool upload) override {
    if (!upload) {
      cudaGraphicsUnmapResources(1, &resource_, 0);
      return;
    }
    CUDA_CHECK(cudaGraphicsUnmapResources(1, &resource_, 0));
    // Buffer -> texture on the GPU: with a bound unpack buffer the pointer is an offset.
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    GL_CHECK(glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE,
                             nullptr));
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  }

 private:
  void unregister() {
    if (resource_) cudaGraphicsUnregisterResource(resource_);
    resource_ = nullptr;
  }

  GLuint pbo_ = 0;                             // RGBA8, rows bottom to top, GPU memory
  cudaGraphicsResource_t resource_ = nullptr;  // pbo_ as CUDA sees it, registered for this size
};

}  // namespace

std::unique_ptr<DisplaySurface> make_interop_surface() {
  return std::make_unique<InteropSurface>();
}

#else

std::unique_ptr<DisplaySurface> make_interop_surface() {
  throw Error("this build has no CUDA, so no CUDA-GL interop");
}

#endif

}  // namespace oc
