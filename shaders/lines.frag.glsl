#version 330 core
in vec4 g_color;
out vec4 frag_color;
void main() { frag_color = vec4(g_color.rgb * g_color.a, g_color.a); }  // premultiplied
