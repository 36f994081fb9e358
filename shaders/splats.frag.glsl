#version 330 core
in vec4 g_color;
in vec2 g_offset;  // pixel offset from the splat centre
flat in vec3 g_conic;
out vec4 frag_color;
void main() {
  vec2 d = g_offset;
  float r2 = g_conic.x * d.x * d.x + 2.0 * g_conic.y * d.x * d.y + g_conic.z * d.y * d.y;
  if (r2 > 8.0) discard;
  float alpha = min(0.99, g_color.a * exp(-0.5 * r2));
  if (alpha < 1.0 / 255.0) discard;
  frag_color = vec4(g_color.rgb * alpha, alpha);  // premultiplied, blended "over" far to near
}
