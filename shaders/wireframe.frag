#version 330 core
uniform vec4 line_color;  // sRGB colour, alpha = opacity
in float fade;            // depth fade factor of the opacity (wireframe.vert)
out vec4 color;
void main() { color = vec4(line_color.rgb, line_color.a * fade); }
