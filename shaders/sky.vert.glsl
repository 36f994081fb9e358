#version 330 core
// One triangle over the whole viewport, its corners from gl_VertexID (no vertex buffer).
void main() {
  vec2 corner = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(corner * 2.0 - 1.0, 1.0, 1.0);
}
