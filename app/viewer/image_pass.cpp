#include "app/viewer/image_pass.h"

#include "app/viewer/gl_check.h"

namespace oc {

ImagePass::ImagePass()
    : program_("image.vert", "image.frag"),
      u_image_(program_.uniform("image")),
      u_origin_(program_.uniform("viewport_origin")),
      u_viewport_(program_.uniform("viewport_size")),
      u_exact_(program_.uniform("exact")) {
  GL_CHECK(glGenVertexArrays(1, &vao_));
}

ImagePass::~ImagePass() {
  glDeleteVertexArrays(1, &vao_);
}

void ImagePass::draw(GLuint texture, int tex_width, int tex_height, int viewport_x, int viewport_y,
                     int viewport_width, int viewport_height) {
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(program_.id());
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture);
  glUniform1i(u_image_, 0);
  glUniform2f(u_origin_, float(viewport_x), float(viewport_y));
  glUniform2f(u_viewport_, float(viewport_width), float(viewport_height));
  glUniform1i(u_exact_, tex_width == viewport_width && tex_height == viewport_height ? 1 : 0);
  glBindVertexArray(vao_);
  GL_CHECK(glDrawArrays(GL_TRIANGLES, 0, 3));
  glBindVertexArray(0);
}

}  // namespace oc
