#version 330 core
// Round points of a fixed pixel size.
uniform mat4 u_view_proj;
uniform float u_point_size;
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_color;
out vec3 v_color;
void main() {
  gl_Position = u_view_proj * vec4(a_position, 1.0);
  gl_PointSize = u_point_size;
  v_color = a_color;
}
