#version 330 core
// A tiny box (a few pixels, app/viewer_core/wireframe_split.h) as the outline of the screen
// rectangle of its corners (wire_points.vert): the pixels whose centres lie within half a pixel of
// its border. At that size the 12 edges light the same pixels but for one or two inside, at half
// the cost of wire_points.frag on llvmpipe.
uniform vec4 line_color;  // sRGB colour, alpha = opacity
in float fade;            // depth fade factor of the opacity
flat in vec4 rect;        // lo.xy, hi.xy, window pixels
out vec4 color;
void main() {
  vec2 p = gl_FragCoord.xy;  // pixel centre, window pixels
  vec2 below = p - rect.xy, above = rect.zw - p;
  if (min(min(below.x, below.y), min(above.x, above.y)) < -0.5) discard;  // outside (a square
                                                                          // point, a flat box)
  if (min(min(below.x, below.y), min(above.x, above.y)) > 0.5) discard;  // inside
  color = vec4(line_color.rgb, line_color.a * fade);
}
