#version 330 core
// The 12 projected edges of a small box (wire_points.vert) inside its point: a pixel is lit when
// its centre lies on an edge's span along the edge's major axis (half a pixel past each end) and
// within half a pixel of it along the minor axis, the pixels a 1-pixel GL line lights.
uniform vec4 line_color;   // sRGB colour, alpha = opacity
in float fade;             // depth fade factor of the opacity
flat in vec4 corners[4];   // corner 2i in .xy, 2i + 1 in .zw, window pixels
out vec4 color;
// The unit cube's 12 edges as pairs of corners (bit 0 = x, bit 1 = y, bit 2 = z).
const int kEdgeCorners[24] =
    int[24](0, 1, 2, 3, 4, 5, 6, 7, 0, 2, 1, 3, 4, 6, 5, 7, 0, 4, 1, 5, 2, 6, 3, 7);
vec2 corner(int k) { return (k & 1) == 0 ? corners[k >> 1].xy : corners[k >> 1].zw; }
bool on_edge(vec2 p, vec2 a, vec2 b) {
  vec2 d = b - a;
  bool x_major = abs(d.x) >= abs(d.y);
  float major = x_major ? p.x : p.y, a_major = x_major ? a.x : a.y, b_major = x_major ? b.x : b.y;
  float minor = x_major ? p.y : p.x, a_minor = x_major ? a.y : a.x, d_minor = x_major ? d.y : d.x;
  float d_major = b_major - a_major;
  if (major < min(a_major, b_major) - 0.5 || major > max(a_major, b_major) + 0.5) return false;
  float t = abs(d_major) > 1e-6 ? clamp((major - a_major) / d_major, 0.0, 1.0) : 0.0;
  return abs(minor - (a_minor + t * d_minor)) <= 0.5;
}
void main() {
  vec2 p = gl_FragCoord.xy;  // pixel centre, window pixels
  bool lit = false;
  for (int e = 0; e < 12; ++e)
    lit = lit || on_edge(p, corner(kEdgeCorners[2 * e]), corner(kEdgeCorners[2 * e + 1]));
  if (!lit) discard;
  color = vec4(line_color.rgb, line_color.a * fade);
}
