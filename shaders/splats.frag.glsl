#version 330 core
in vec4 v_color;
in vec2 v_offset;  // pixel offset from the splat centre
flat in vec3 v_conic;
out vec4 frag_color;
void main() {
  vec2 d = v_offset;
  float r2 = v_conic.x * d.x * d.x + 2.0 * v_conic.y * d.x * d.y + v_conic.z * d.y * d.y;
  if (r2 > 8.0) discard;
  float alpha = min(0.99, v_color.a * exp(-0.5 * r2));
  if (alpha < 1.0 / 255.0) discard;
  frag_color = vec4(v_color.rgb * alpha, alpha);  // premultiplied, blended "over" far to near
}
