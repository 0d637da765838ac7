#version 330 core
// One octree box per instance: the unit cube's 8 corners (attribute 0, from the shared corner
// buffer; 24 indices make its 12 edges) scaled and moved to the instance's box (attribute 1).
// World units in, clip space out, with the path tracer's camera (glm::lookAt / glm::perspective,
// app/viewer/camera_gl.h). Depth fade: a vertex at distance fade_near from the eye keeps the full
// opacity, one at fade_far a quarter of it, linearly between (fade_far <= fade_near: no fade).
layout(location = 0) in vec3 corner;  // 0 or 1 per axis
layout(location = 1) in vec4 box;     // xyz = minimum corner, w = edge length (world units)
uniform mat4 view_projection;
uniform vec3 eye;  // world units
uniform float fade_near, fade_far;
out float fade;
void main() {
  vec3 p = box.xyz + corner * box.w;
  gl_Position = view_projection * vec4(p, 1.0);
  float span = fade_far - fade_near;
  fade = span > 0.0 ? 1.0 - 0.75 * clamp((distance(p, eye) - fade_near) / span, 0.0, 1.0) : 1.0;
}
