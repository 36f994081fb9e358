#version 330 core
uniform bool u_round;  // discs from 3 px up; smaller points stay square so they do not vanish
in vec3 v_color;
out vec4 frag_color;
void main() {
  if (u_round) {
    vec2 d = gl_PointCoord * 2.0 - 1.0;
    if (dot(d, d) > 1.0) discard;
  }
  frag_color = vec4(v_color, 1.0);
}
