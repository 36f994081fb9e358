#version 330 core
// Points of a fixed pixel size (glPointSize: llvmpipe is faster than with a per-vertex size).
uniform mat4 u_view_proj;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_color;
out vec3 v_color;
void main() {
  gl_Position = u_view_proj * vec4(a_position, 1.0);
  v_color = a_color;
}
