// The octree wireframe overlay, instanced: one shared buffer of the unit cube's 8 corners with the
// 24 indices of its 12 edges, and one instance buffer of boxes (WireBox, 16 bytes each) uploaded
// once per octree; a draw is one glDrawElementsInstanced over a run of boxes (one level, the
// leaves, or every level: app/viewer_core/wireframe_boxes.h), as GL_LINES with the path tracer's
// camera, blended over the image, far edges fading (shaders/wireframe.vert).
#pragma once

#include <glad/gl.h>

#include <cstddef>

#include "app/viewer/shader_program.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "render/camera.h"

namespace oc {

class Wireframe {
 public:
  Wireframe();
  ~Wireframe();
  Wireframe(const Wireframe&) = delete;
  Wireframe& operator=(const Wireframe&) = delete;

  // Uploads the boxes (replacing the previous octree's). Throws oc::Error on GL failure.
  void upload(const WireframeBoxes& boxes);
  // Draws boxes[range] over the bound framebuffer's current viewport, an image of width x height
  // pixels. fade_near/fade_far: eye distances (world units) of full and quarter opacity.
  void draw(const Camera& camera, int width, int height, const WireframeStyle& style,
            const WireRange& range, float fade_near, float fade_far);
  size_t boxes() const { return boxes_; }

 private:
  ShaderProgram program_;
  GLint u_view_projection_, u_color_, u_eye_, u_fade_near_, u_fade_far_;
  GLuint vao_ = 0, corners_ = 0, edges_ = 0, instances_ = 0;
  size_t boxes_ = 0;
};

}  // namespace oc
