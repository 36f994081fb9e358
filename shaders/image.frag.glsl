#version 330 core
uniform sampler2D u_image;
uniform float u_opacity;
in vec2 v_uv;
out vec4 frag_color;
void main() { frag_color = vec4(texture(u_image, v_uv).rgb * u_opacity, u_opacity); }  // premultiplied
