#include "app/viewer/wireframe.h"

#include <algorithm>
#include <glm/gtc/type_ptr.hpp>
#include <string>

#include "app/viewer/camera_gl.h"
#include "app/viewer/gl_check.h"
#include "base/check.h"

namespace oc {

namespace {
// Corner k of the unit cube: bit 0 = x, bit 1 = y, bit 2 = z.
const GLfloat kCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
// Its 12 edges: corners differing in one bit (4 along x, 4 along y, 4 along z).
const GLubyte kEdges[24] = {0, 1, 2, 3, 4, 5, 6, 7, 0, 2, 1, 3, 4, 6, 5, 7, 0, 4, 1, 5, 2, 6, 3, 7};
// Texture units of the edge program's two texture buffers.
constexpr GLint kBoxesUnit = 0, kIdsUnit = 1;
}  // namespace

Wireframe::Common Wireframe::common_of(const ShaderProgram& p) {
  return Common{p.uniform("view_projection"), p.uniform("line_color"), p.uniform("eye"),
                p.uniform("fade_near"), p.uniform("fade_far")};
}

Wireframe::Wireframe()
    : lines_("wireframe.vert", "wireframe.frag"),
      outlines_("wire_points.vert", "wire_outline.frag"),
      points_("wire_points.vert", "wire_points.frag"),
      edges_("wire_edges.vert", "wireframe.frag"),
      lines_u_(common_of(lines_)),
      outlines_u_(common_of(outlines_)),
      points_u_(common_of(points_)),
      edges_u_(common_of(edges_)),
      outlines_viewport_(outlines_.uniform("viewport")),
      points_viewport_(points_.uniform("viewport")),
      edges_boxes_(edges_.uniform("boxes")),
      edges_ids_(edges_.uniform("box_ids")),
      edges_id_first_(edges_.uniform("id_first")) {
  GLuint vaos[2];
  GL_CHECK(glGenVertexArrays(2, vaos));
  vao_lines_ = vaos[0];
  vao_points_ = vaos[1];
  GLuint buffers[4];
  GL_CHECK(glGenBuffers(4, buffers));
  corners_ = buffers[0];
  edge_indices_ = buffers[1];
  instances_ = buffers[2];
  ids_ = buffers[3];
  GLuint textures[2];
  GL_CHECK(glGenTextures(2, textures));
  boxes_texture_ = textures[0];
  ids_texture_ = textures[1];

  // The instanced lines: unit-cube corners per vertex, the box per instance.
  glBindVertexArray(vao_lines_);
  glBindBuffer(GL_ARRAY_BUFFER, corners_);
  GL_CHECK(glBufferData(GL_ARRAY_BUFFER, sizeof(kCorners), kCorners, GL_STATIC_DRAW));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(GLfloat), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, edge_indices_);  // recorded in the VAO
  GL_CHECK(glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(kEdges), kEdges, GL_STATIC_DRAW));
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(WireBox), nullptr);
  GL_CHECK(glVertexAttribDivisor(1, 1));  // one box per instance

  // The points: the box per vertex, the indices from ids_.
  glBindVertexArray(vao_points_);
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(WireBox), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ids_);  // recorded in the VAO
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);

  // The edges read both buffers as texture buffers: boxes as RGBA32F, indices as R32UI.
  glBindTexture(GL_TEXTURE_BUFFER, boxes_texture_);
  GL_CHECK(glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, instances_));
  glBindTexture(GL_TEXTURE_BUFFER, ids_texture_);
  GL_CHECK(glTexBuffer(GL_TEXTURE_BUFFER, GL_R32UI, ids_));
  glBindTexture(GL_TEXTURE_BUFFER, 0);
}

Wireframe::~Wireframe() {
  const GLuint textures[2] = {boxes_texture_, ids_texture_};
  glDeleteTextures(2, textures);
  const GLuint buffers[4] = {corners_, edge_indices_, instances_, ids_};
  glDeleteBuffers(4, buffers);
  const GLuint vaos[2] = {vao_lines_, vao_points_};
  glDeleteVertexArrays(2, vaos);
}

void Wireframe::upload(const WireframeBoxes& boxes) {
  boxes_ = 0;
  GLint max_texels = 0;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
  if (boxes.boxes.size() > size_t(max_texels))
    throw Error("wireframe: " + std::to_string(boxes.boxes.size()) +
                " boxes, but this GL's texture buffers hold at most " + std::to_string(max_texels));
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(boxes.boxes.size() * sizeof(WireBox)),
                        boxes.boxes.empty() ? nullptr : boxes.boxes.data(), GL_STATIC_DRAW));
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  boxes_ = boxes.boxes.size();
}

void Wireframe::set_common(const ShaderProgram& program, const Common& u, const Camera& camera,
                           int width, int height, const WireframeStyle& style, float fade_near,
                           float fade_far) {
  const glm::mat4 vp = view_projection(camera, width, height);
  glUseProgram(program.id());
  glUniformMatrix4fv(u.view_projection, 1, GL_FALSE, glm::value_ptr(vp));
  glUniform4f(u.color, style.color[0], style.color[1], style.color[2], style.opacity);
  glUniform3f(u.eye, camera.eye.x, camera.eye.y, camera.eye.z);
  glUniform1f(u.fade_near, style.depth_fade ? fade_near : 0.0f);
  glUniform1f(u.fade_far, style.depth_fade ? fade_far : 0.0f);
}

void Wireframe::draw(const WireframeBoxes& boxes, const Camera& camera, int width, int height,
                     const WireframeStyle& style, const WireRange& range, float fade_near,
                     float fade_far) {
  split_.outlines.clear();
  split_.points.clear();
  split_.edges.clear();
  if (range.count == 0 || range.first + range.count > boxes_ || boxes.boxes.size() != boxes_ ||
      width <= 0 || height <= 0)
    return;
  // Points wider than the GL allows go as lines: a box's rectangle is at most about twice its edge
  // (wire_points.vert) and one pixel more.
  GLfloat point_sizes[2] = {1.0f, 1.0f};
  glGetFloatv(GL_POINT_SIZE_RANGE, point_sizes);
  const double widest = 0.5 * (double(point_sizes[1]) - 1.0);
  split_wire_boxes(boxes, range, camera, height, std::min(style.max_outline_px, widest),
                   std::min(style.max_point_px, widest), split_);
  const size_t outlines = split_.outlines.size(), points = split_.points.size(),
               edges = split_.edges.size();
  ids_upload_.clear();
  ids_upload_.insert(ids_upload_.end(), split_.outlines.begin(), split_.outlines.end());
  ids_upload_.insert(ids_upload_.end(), split_.points.begin(), split_.points.end());
  ids_upload_.insert(ids_upload_.end(), split_.edges.begin(), split_.edges.end());
  glBindBuffer(GL_ARRAY_BUFFER, ids_);
  GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(ids_upload_.size() * sizeof(uint32_t)),
                        ids_upload_.data(), GL_STREAM_DRAW));
  glBindBuffer(GL_ARRAY_BUFFER, 0);

  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_DEPTH_TEST);
  draw_points(outlines_, outlines_u_, outlines_viewport_, 0, outlines, camera, width, height, style,
              fade_near, fade_far);
  draw_points(points_, points_u_, points_viewport_, outlines, points, camera, width, height, style,
              fade_near, fade_far);
  if (edges > 0) {
    set_common(edges_, edges_u_, camera, width, height, style, fade_near, fade_far);
    glUniform1i(edges_boxes_, kBoxesUnit);
    glUniform1i(edges_ids_, kIdsUnit);
    glUniform1i(edges_id_first_, GLint(outlines + points));
    glActiveTexture(GL_TEXTURE0 + kBoxesUnit);
    glBindTexture(GL_TEXTURE_BUFFER, boxes_texture_);
    glActiveTexture(GL_TEXTURE0 + kIdsUnit);
    glBindTexture(GL_TEXTURE_BUFFER, ids_texture_);
    glBindVertexArray(vao_points_);  // no attribute is read; core GL needs a bound VAO
    GL_CHECK(glDrawArrays(GL_LINES, 0, GLsizei(24 * edges)));
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    glActiveTexture(GL_TEXTURE0 + kBoxesUnit);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
  }
  glBindVertexArray(0);
  glDisable(GL_BLEND);
}

void Wireframe::draw_points(const ShaderProgram& program, const Common& u, GLint viewport_uniform,
                            size_t first, size_t count, const Camera& camera, int width, int height,
                            const WireframeStyle& style, float fade_near, float fade_far) {
  if (count == 0) return;
  set_common(program, u, camera, width, height, style, fade_near, fade_far);
  GLint vp[4];
  glGetIntegerv(GL_VIEWPORT, vp);
  glUniform4f(viewport_uniform, float(vp[0]), float(vp[1]), float(vp[2]), float(vp[3]));
  glEnable(GL_PROGRAM_POINT_SIZE);
  glBindVertexArray(vao_points_);
  GL_CHECK(glDrawElements(GL_POINTS, GLsizei(count), GL_UNSIGNED_INT,
                          reinterpret_cast<const void*>(first * sizeof(uint32_t))));
  glDisable(GL_PROGRAM_POINT_SIZE);
}

void Wireframe::draw_instanced_lines(const Camera& camera, int width, int height,
                                     const WireframeStyle& style, const WireRange& range,
                                     float fade_near, float fade_far) {
  if (range.count == 0 || range.first + range.count > boxes_ || width <= 0 || height <= 0) return;
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_DEPTH_TEST);
  set_common(lines_, lines_u_, camera, width, height, style, fade_near, fade_far);
  glBindVertexArray(vao_lines_);
  // The run starts at its first box: GL 3.3 has no base instance, so the instance attribute
  // points there.
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(WireBox),
                        reinterpret_cast<const void*>(range.first * sizeof(WireBox)));
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  GL_CHECK(glDrawElementsInstanced(GL_LINES, 24, GL_UNSIGNED_BYTE, nullptr, GLsizei(range.count)));
  glBindVertexArray(0);
  glDisable(GL_BLEND);
}

}  // namespace oc
