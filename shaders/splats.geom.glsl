#version 330 core
// The quad of one projected splat (splats.vert.glsl): centre +- axis1 +- axis2 in pixels, so the
// projection runs once per splat instead of once per corner.
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport;
in vec4 v_color[];
in vec4 v_axes[];
in vec3 v_center[];
in vec3 v_conic[];
out vec4 g_color;
out vec2 g_offset;  // pixel offset from the splat centre
flat out vec3 g_conic;
void main() {
  vec3 c = v_center[0];
  if (c.z > 1.0) return;  // culled, or beyond the far plane where the rasteriser would clip it anyway
  for (int k = 0; k < 4; ++k) {
    vec2 offset = ((k & 1) == 0 ? -1.0 : 1.0) * v_axes[0].xy + ((k & 2) == 0 ? -1.0 : 1.0) * v_axes[0].zw;
    vec2 pixel = c.xy + offset;
    gl_Position = vec4(2.0 * (pixel.x + 0.5) / u_viewport.x - 1.0, 1.0 - 2.0 * (pixel.y + 0.5) / u_viewport.y, c.z, 1.0);
    g_color = v_color[0];
    g_offset = offset;
    g_conic = v_conic[0];
    EmitVertex();
  }
  EndPrimitive();
}
