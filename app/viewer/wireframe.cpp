#include "app/viewer/wireframe.h"

#include <glm/gtc/type_ptr.hpp>

#include "app/viewer/camera_gl.h"
#include "app/viewer/gl_check.h"

namespace oc {

namespace {
// Corner k of the unit cube: bit 0 = x, bit 1 = y, bit 2 = z.
const GLfloat kCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                                {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
// Its 12 edges: corners differing in one bit (4 along x, 4 along y, 4 along z).
const GLubyte kEdges[24] = {0, 1, 2, 3, 4, 5, 6, 7, 0, 2, 1, 3, 4, 6, 5, 7, 0, 4, 1, 5, 2, 6, 3, 7};
}  // namespace

Wireframe::Wireframe()
    : program_("wireframe.vert", "wireframe.frag"),
      u_view_projection_(program_.uniform("view_projection")),
      u_color_(program_.uniform("line_color")),
      u_eye_(program_.uniform("eye")),
      u_fade_near_(program_.uniform("fade_near")),
      u_fade_far_(program_.uniform("fade_far")) {
  GL_CHECK(glGenVertexArrays(1, &vao_));
  GLuint buffers[3];
  GL_CHECK(glGenBuffers(3, buffers));
  corners_ = buffers[0];
  edges_ = buffers[1];
  instances_ = buffers[2];
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, corners_);
  GL_CHECK(glBufferData(GL_ARRAY_BUFFER, sizeof(kCorners), kCorners, GL_STATIC_DRAW));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(GLfloat), nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, edges_);  // recorded in the VAO
  GL_CHECK(glBufferData(GL_ELEMENT_ARRAY_BUFFER, sizeof(kEdges), kEdges, GL_STATIC_DRAW));
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(WireBox), nullptr);
  GL_CHECK(glVertexAttribDivisor(1, 1));  // one box per instance
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

Wireframe::~Wireframe() {
  const GLuint buffers[3] = {corners_, edges_, instances_};
  glDeleteBuffers(3, buffers);
  glDeleteVertexArrays(1, &vao_);
}

void Wireframe::upload(const WireframeBoxes& boxes) {
  glBindBuffer(GL_ARRAY_BUFFER, instances_);
  boxes_ = 0;
  GL_CHECK(glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(boxes.boxes.size() * sizeof(WireBox)),
                        boxes.boxes.empty() ? nullptr : boxes.boxes.data(), GL_STATIC_DRAW));
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  boxes_ = boxes.boxes.size();
}

void Wireframe::draw(const Camera& camera, int width, int height, const WireframeStyle& style,
                     const WireRange& range, float fade_near, float fade_far) {
  if (range.count == 0 || range.first + range.count > boxes_ || width <= 0 || height <= 0) return;
  const glm::mat4 vp = view_projection(camera, width, height);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(program_.id());
  glUniformMatrix4fv(u_view_projection_, 1, GL_FALSE, glm::value_ptr(vp));
  glUniform4f(u_color_, style.color[0], style.color[1], style.color[2], style.opacity);
  glUniform3f(u_eye_, camera.eye.x, camera.eye.y, camera.eye.z);
  glUniform1f(u_fade_near_, style.depth_fade ? fade_near : 0.0f);
  glUniform1f(u_fade_far_, style.depth_fade ? fade_far : 0.0f);
  glBindVertexArray(vao_);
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
