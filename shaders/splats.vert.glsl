#version 330 core
// EWA splatting (formats.md section 9), the same maths as splat/cpu_rasterizer.cpp, once per splat: one
// point per splat in sorted order; this projects it, splats.geom.glsl emits its quad in pixel space.
uniform samplerBuffer u_geometry;  // 3 texels per splat: (x, y, z, opacity), (sxx, sxy, sxz, syy), (syz, szz, -, -)
uniform samplerBuffer u_colors;    // RGBA8 per splat
uniform int u_count;               // splats in the buffers: indices of an older, longer order are skipped
uniform mat4 u_view;               // world to camera, OpenCV axes
uniform vec4 u_intrinsics;         // fx, fy, cx, cy in pixels
uniform vec2 u_viewport;           // width, height in pixels
uniform vec2 u_depth_map;          // NDC z = u_depth_map.x + u_depth_map.y / z_camera
uniform float u_near;
uniform float u_lod_scale;         // level of detail: every k-th splat drawn, each sqrt(k) times larger
layout(location = 0) in uint a_index;
out vec4 v_color;
out vec4 v_axes;    // semi-axes 1 and 2 in pixels
out vec3 v_center;  // pixel x, y and NDC depth; depth 2 (outside the clip volume) when culled
out vec3 v_conic;

const float kLowPass = 0.3;
const float kSigmas = 2.8284271;
const float kMaxAxis = 1024.0;

void main() {
  v_center = vec3(0.0, 0.0, 2.0);
  int i = int(a_index);
  if (i >= u_count) return;
  vec4 g0 = texelFetch(u_geometry, 3 * i);
  vec3 t = (u_view * vec4(g0.xyz, 1.0)).xyz;
  if (t.z <= u_near) return;
  vec4 g1 = texelFetch(u_geometry, 3 * i + 1);
  vec4 g2 = texelFetch(u_geometry, 3 * i + 2);
  float fx = u_intrinsics.x, fy = u_intrinsics.y;
  vec2 lim = 1.3 * 0.5 * u_viewport / vec2(fx, fy);
  vec2 tc = clamp(t.xy / t.z, -lim, lim) * t.z;
  // Column-major: J is 2x3 (mat3x2), J * W * Sigma * (J * W)^T is the 2D covariance.
  mat3x2 j = mat3x2(fx / t.z, 0.0, 0.0, fy / t.z, -fx * tc.x / (t.z * t.z), -fy * tc.y / (t.z * t.z));
  mat3x2 jw = j * mat3(u_view);
  mat3 sigma = mat3(g1.x, g1.y, g1.z, g1.y, g1.w, g2.x, g1.z, g2.x, g2.y) * (u_lod_scale * u_lod_scale);
  mat2 cov = jw * sigma * transpose(jw);
  float a = cov[0][0] + kLowPass, b = cov[0][1], c = cov[1][1] + kLowPass;
  float det = a * c - b * b;
  if (!(det > 0.0)) return;
  float mid = 0.5 * (a + c);
  float rad = sqrt(max(0.1, mid * mid - det));
  float l1 = mid + rad, l2 = mid - rad;
  if (!(l2 > 0.0)) return;
  vec2 v1 = normalize(a >= c ? vec2(l1 - c, b) : vec2(b, l1 - a));
  vec2 v2 = vec2(-v1.y, v1.x);
  vec2 axis1 = v1 * min(kSigmas * sqrt(l1), kMaxAxis);
  vec2 axis2 = v2 * min(kSigmas * sqrt(l2), kMaxAxis);
  vec2 center = vec2(fx, fy) * t.xy / t.z + u_intrinsics.zw;
  vec2 extent = abs(axis1) + abs(axis2);
  if (any(lessThan(center + extent, vec2(-0.5))) || any(greaterThan(center - extent, u_viewport - 0.5))) return;
  v_center = vec3(center, u_depth_map.x + u_depth_map.y / t.z);
  v_axes = vec4(axis1, axis2);
  v_conic = vec3(c, -b, a) / det;
  v_color = vec4(texelFetch(u_colors, i).rgb, g0.w);
}
