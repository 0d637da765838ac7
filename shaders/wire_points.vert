#version 330 core
// A box small on screen as one point (app/viewer_core/wireframe_split.h): the box buffer is read
// per vertex (attribute 1; the element indices pick the boxes), and the point covers the screen
// rectangle of the box's 8 projected corners, one pixel wider each way like the lines it replaces;
// wire_points.frag draws the 12 projected edges inside it. World units in, clip space out, with
// the path tracer's camera (app/viewer/camera_gl.h). Depth fade as in wireframe.vert, at the box's
// centre. The split keeps boxes reaching to or behind the eye out of here (no clipping needed).
layout(location = 1) in vec4 box;  // xyz = minimum corner, w = edge length (world units)
uniform mat4 view_projection;
uniform vec4 viewport;  // x, y, width, height of the GL viewport, window pixels
uniform vec3 eye;       // world units
uniform float fade_near, fade_far;
out float fade;
flat out vec4 corners[4];  // corner 2i in .xy, 2i + 1 in .zw, window pixels
flat out vec4 rect;        // lo.xy, hi.xy of their screen rectangle, window pixels
void main() {
  // Clip position of corner k = base + (k & 1) ax + (k >> 1 & 1) ay + (k >> 2 & 1) az.
  vec4 base = view_projection * vec4(box.xyz, 1.0);
  vec4 ax = view_projection[0] * box.w, ay = view_projection[1] * box.w;
  vec4 az = view_projection[2] * box.w;
  vec2 lo = vec2(1e30), hi = vec2(-1e30);
  vec2 px[8];
  for (int k = 0; k < 8; ++k) {
    vec4 c = base + float(k & 1) * ax + float((k >> 1) & 1) * ay + float((k >> 2) & 1) * az;
    px[k] = viewport.xy + (c.xy / c.w * 0.5 + 0.5) * viewport.zw;
    lo = min(lo, px[k]);
    hi = max(hi, px[k]);
  }
  for (int i = 0; i < 4; ++i) corners[i] = vec4(px[2 * i], px[2 * i + 1]);
  rect = vec4(lo, hi);
  vec4 centre = base + 0.5 * (ax + ay + az);
  vec2 mid_ndc = ((lo + hi) * 0.5 - viewport.xy) / viewport.zw * 2.0 - 1.0;
  gl_Position = vec4(mid_ndc * centre.w, centre.z, centre.w);
  gl_PointSize = max(hi.x - lo.x, hi.y - lo.y) + 1.0;
  vec3 p = box.xyz + 0.5 * box.w;
  float span = fade_far - fade_near;
  fade = span > 0.0 ? 1.0 - 0.75 * clamp((distance(p, eye) - fade_near) / span, 0.0, 1.0) : 1.0;
}
