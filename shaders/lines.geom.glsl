#version 330 core
// Widens each segment into a screen-space quad of u_width pixels (core GL has no wide lines), after
// clipping it to the near plane so segments passing behind the camera stay correct.
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport;
uniform float u_width;
in vec4 v_color[];
out vec4 g_color;
void main() {
  vec4 a = gl_in[0].gl_Position, b = gl_in[1].gl_Position;
  vec4 ca = v_color[0], cb = v_color[1];
  float da = a.z + a.w, db = b.z + b.w;  // signed distance to the near plane z = -w
  if (da < 0.0 && db < 0.0) return;
  if (da < 0.0) { float t = da / (da - db); a = mix(a, b, t); ca = mix(ca, cb, t); }
  if (db < 0.0) { float t = db / (db - da); b = mix(b, a, t); cb = mix(cb, ca, t); }
  vec2 half_size = 0.5 * u_viewport;
  vec2 pa = a.xy / a.w * half_size, pb = b.xy / b.w * half_size;
  vec2 dir = pb - pa;
  dir = length(dir) > 1e-6 ? normalize(dir) : vec2(1.0, 0.0);
  vec2 offset = vec2(-dir.y, dir.x) * (0.5 * u_width) / half_size;
  g_color = ca; gl_Position = vec4(a.xy + offset * a.w, a.zw); EmitVertex();
  g_color = ca; gl_Position = vec4(a.xy - offset * a.w, a.zw); EmitVertex();
  g_color = cb; gl_Position = vec4(b.xy + offset * b.w, b.zw); EmitVertex();
  g_color = cb; gl_Position = vec4(b.xy - offset * b.w, b.zw); EmitVertex();
  EndPrimitive();
}
