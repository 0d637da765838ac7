#version 330 core
// Shows the tone-mapped image (RGBA8 texture, row 0 = bottom, as Renderer::tonemap writes with
// flip_y) over the viewport (the image's rectangle of the window). At 1:1 size texels are fetched exactly; a reduced render (while the
// camera moves) is stretched with bilinear filtering.
uniform sampler2D image;
uniform vec2 viewport_origin;  // framebuffer pixels, GL's bottom-left origin
uniform vec2 viewport_size;    // framebuffer pixels
uniform bool exact;          // texture size == viewport size
out vec4 color;
void main() {
  vec2 p = gl_FragCoord.xy - viewport_origin;
  if (exact) {
    color = texelFetch(image, ivec2(p), 0);
  } else {
    color = texture(image, p / viewport_size);
  }
}
