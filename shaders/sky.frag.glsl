#version 330 core
// The sky map (recon/fusion/sky_map.h) seen through the camera: each fragment's world direction,
// looked up in the equirectangular map, whose colours are premultiplied by its alpha (its edge fades).
uniform mat3 u_ray;      // OpenCV pixel (u, v, 1) to world direction: the camera's rotation times K^-1
uniform vec2 u_origin;   // the viewport's lower-left corner, window coordinates
uniform float u_height;  // the camera's image height, pixels
uniform sampler2D u_sky;
out vec4 frag_color;
const float kPi = 3.14159265358979;
void main() {
  // Fragment centre (x, y) from the bottom is OpenCV pixel (x - 0.5, height - y - 0.5): render/camera.h.
  vec2 p = gl_FragCoord.xy - u_origin;
  vec3 d = normalize(u_ray * vec3(p.x - 0.5, u_height - p.y - 0.5, 1.0));
  vec2 uv = vec2((atan(d.x, d.z) + kPi) / (2.0 * kPi), (0.5 * kPi - asin(clamp(-d.y, -1.0, 1.0))) / kPi);
  frag_color = texture(u_sky, uv);
}
