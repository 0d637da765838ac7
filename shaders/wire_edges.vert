#version 330 core
// A box large on screen as its 12 edges, one draw of GL_LINES over 24 vertices per box with no
// vertex buffer: vertex v is end v % 2 of edge (v % 24) / 2 of box box_ids[id_first + v / 24],
// read from the box buffer as a texture buffer (one RGBA32F texel per box). World units in, clip
// space out (app/viewer/camera_gl.h). Depth fade as in wireframe.vert.
uniform samplerBuffer boxes;     // xyz = minimum corner, w = edge length (world units)
uniform usamplerBuffer box_ids;  // indices into boxes (app/viewer_core/wireframe_split.h)
uniform int id_first;
uniform mat4 view_projection;
uniform vec3 eye;  // world units
uniform float fade_near, fade_far;
out float fade;
// The unit cube's 12 edges as pairs of corners (bit 0 = x, bit 1 = y, bit 2 = z).
const int kEdgeCorners[24] =
    int[24](0, 1, 2, 3, 4, 5, 6, 7, 0, 2, 1, 3, 4, 6, 5, 7, 0, 4, 1, 5, 2, 6, 3, 7);
void main() {
  int id = int(texelFetch(box_ids, id_first + gl_VertexID / 24).r);
  vec4 box = texelFetch(boxes, id);
  int k = kEdgeCorners[gl_VertexID % 24];
  vec3 p = box.xyz + vec3(float(k & 1), float((k >> 1) & 1), float((k >> 2) & 1)) * box.w;
  gl_Position = view_projection * vec4(p, 1.0);
  float span = fade_far - fade_near;
  fade = span > 0.0 ? 1.0 - 0.75 * clamp((distance(p, eye) - fade_near) / span, 0.0, 1.0) : 1.0;
}
