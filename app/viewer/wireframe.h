// The octree wireframe overlay. The boxes (WireBox, 16 bytes each) are uploaded once per octree
// into one GL buffer; each frame the run of boxes to draw (one level, the leaves, or every level:
// app/viewer_core/wireframe_boxes.h) is split on the CPU by size on screen
// (app/viewer_core/wireframe_split.h) into two index lists, uploaded into a second buffer, and
// drawn with the path tracer's camera, blended over the image, far boxes fading:
//  - boxes under style.max_outline_px and under style.max_point_px pixels: one GL_POINTS draw
//    each, one point per box read from the box buffer per vertex through the indices, drawing the
//    outline of the box's screen rectangle (shaders/wire_outline.frag) or its 12 projected edges
//    (shaders/wire_points.*);
//  - the others: one GL_LINES draw of 24 vertices per box, the box fetched from the box buffer as
//    a texture buffer (shaders/wire_edges.vert).
// Both are single draws over the shared box buffer with the unit cube in the shader. Mesa's
// llvmpipe runs its whole vertex pipeline once per GL instance, so glDraw*Instanced costs about
// 10 us a box there; draw_instanced_lines (the former path, the benchmark's baseline) keeps it.
#pragma once

#include <glad/gl.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "app/viewer/shader_program.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "app/viewer_core/wireframe_split.h"
#include "render/camera.h"

namespace oc {

class Wireframe {
 public:
  Wireframe();
  ~Wireframe();
  Wireframe(const Wireframe&) = delete;
  Wireframe& operator=(const Wireframe&) = delete;

  // Uploads the boxes (replacing the previous octree's). Throws oc::Error on GL failure or when
  // the GL's texture buffers cannot hold that many boxes.
  void upload(const WireframeBoxes& boxes);
  // Draws boxes.boxes[range] (the boxes last uploaded) over the bound framebuffer's current
  // viewport, an image of width x height pixels. fade_near/fade_far: eye distances (world units)
  // of full and quarter opacity.
  void draw(const WireframeBoxes& boxes, const Camera& camera, int width, int height,
            const WireframeStyle& style, const WireRange& range, float fade_near, float fade_far);
  // The same boxes, every one as 12 instanced GL_LINES (glDrawElementsInstanced, one instance a
  // box): the former path, for the benchmark's comparison.
  void draw_instanced_lines(const Camera& camera, int width, int height,
                            const WireframeStyle& style, const WireRange& range, float fade_near,
                            float fade_far);
  size_t boxes() const { return boxes_; }
  // The split of the last draw: how many boxes went as points (outlines and 12 projected edges)
  // and as 12 lines.
  size_t last_outlines() const { return split_.outlines.size(); }
  size_t last_points() const { return split_.points.size(); }
  size_t last_edges() const { return split_.edges.size(); }

 private:
  // A program's uniforms that all three share.
  struct Common {
    GLint view_projection, color, eye, fade_near, fade_far;
  };
  static Common common_of(const ShaderProgram& program);
  static void set_common(const ShaderProgram& program, const Common& u, const Camera& camera,
                         int width, int height, const WireframeStyle& style, float fade_near,
                         float fade_far);

  // Draws `count` boxes from ids_ at index `first` as points with `program`.
  void draw_points(const ShaderProgram& program, const Common& u, GLint viewport_uniform,
                   size_t first, size_t count, const Camera& camera, int width, int height,
                   const WireframeStyle& style, float fade_near, float fade_far);

  ShaderProgram lines_, outlines_, points_, edges_;
  Common lines_u_, outlines_u_, points_u_, edges_u_;
  GLint outlines_viewport_, points_viewport_, edges_boxes_, edges_ids_, edges_id_first_;
  GLuint vao_lines_ = 0, vao_points_ = 0, corners_ = 0, edge_indices_ = 0, instances_ = 0;
  GLuint ids_ = 0, boxes_texture_ = 0, ids_texture_ = 0;
  size_t boxes_ = 0;
  WireSplit split_;
  std::vector<uint32_t> ids_upload_;  // outlines, points, then edges; host memory
};

}  // namespace oc
