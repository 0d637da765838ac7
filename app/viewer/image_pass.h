// Draws a display surface's texture over the current GL viewport (the image's rectangle of the
// window) with one triangle (shaders/image.*).
#pragma once

#include <glad/gl.h>

#include "app/viewer/shader_program.h"

namespace oc {

class ImagePass {
 public:
  ImagePass();
  ~ImagePass();
  ImagePass(const ImagePass&) = delete;
  ImagePass& operator=(const ImagePass&) = delete;

  // texture: RGBA8 of tex_width x tex_height; viewport: the current glViewport, framebuffer
  // pixels, (x, y) its bottom-left corner. Equal sizes are drawn texel for texel; others are
  // stretched (the reduced render while the camera moves).
  void draw(GLuint texture, int tex_width, int tex_height, int viewport_x, int viewport_y,
            int viewport_width, int viewport_height);

 private:
  ShaderProgram program_;
  GLuint vao_ = 0;  // empty: core profile needs one bound to draw
  GLint u_image_, u_origin_, u_viewport_, u_exact_;
};

}  // namespace oc
