#include "recon/synth/shading.h"

#include <algorithm>
#include <cmath>

#include "recon/synth/noise.h"
#include "recon/synth/random.h"

namespace lfg::synth {
namespace {

using Vec = Eigen::Vector3f;

constexpr float kHazeDistance = 250.0f;  // metres for haze to reach 63% (86% at the draw distance)

float positive_mod(float a, float m) {
  const float r = std::fmod(a, m);
  return r < 0 ? r + m : r;
}

// 1 inside [lo, hi], 0 outside, with edges softened over one pixel footprint (reduces aliasing).
float band(float x, float lo, float hi, float footprint) {
  const float w = std::max(footprint, 1e-4f);
  return std::clamp((x - lo) / w + 0.5f, 0.0f, 1.0f) * std::clamp((hi - x) / w + 0.5f, 0.0f, 1.0f);
}

Vec mix(const Vec& a, const Vec& b, float t) { return a + (b - a) * t; }

Vec asphalt(const Street& street, const SurfacePoint& s) {
  const Vec& p = s.street;
  const float patches = fractal_noise(p, 6.0f, 3, s.footprint, 11);
  const float grain = fractal_noise(p, 0.4f, 5, s.footprint, 12);
  Vec c = Vec::Constant(0.13f + 0.08f * patches) * (0.7f + 0.6f * grain);
  const float ay = std::abs(p.y()), f = s.footprint;
  float white = band(ay, 3.5f - 0.075f, 3.5f + 0.075f, f) * band(positive_mod(p.x(), 9.0f), 0, 3.0f, f);  // lane dashes
  white = std::max(white, band(ay, 7.0f - 0.08f, 7.0f + 0.08f, f));                                        // edge lines
  for (float x : street.crosswalks)
    if (std::abs(p.x() - x) < 2.0f && ay < 7.0f)
      white = std::max(white, band(positive_mod(p.y() + 0.25f, 1.0f), 0, 0.5f, f) * band(p.x(), x - 2, x + 2, f));
  const float yellow = band(ay, 0.08f, 0.2f, f);
  if (white <= 0 && yellow <= 0) return c;
  const float wear = 0.75f + 0.25f * fractal_noise(p, 1.0f, 3, f, 13);
  c = mix(c, Vec(0.75f, 0.75f, 0.72f) * wear, white);
  return mix(c, Vec(0.7f, 0.5f, 0.08f) * wear, yellow);
}

Vec sidewalk(const SurfacePoint& s) {
  const Vec& p = s.street;
  const float seam_u = 1.0f - band(positive_mod(p.x(), 0.6f), 0.02f, 0.58f, s.footprint);
  const float seam_v = 1.0f - band(positive_mod(p.y(), 0.6f), 0.02f, 0.58f, s.footprint);
  const float seam = std::max(seam_u, seam_v);
  const float n = fractal_noise(p, 0.8f, 5, s.footprint, 21);
  // Each slab has its own shade.
  const float slab = lattice_hash(static_cast<int32_t>(std::floor(p.x() / 0.6f)), static_cast<int32_t>(std::floor(p.y() / 0.6f)), 0, 22);
  const Vec c = Vec(0.47f, 0.46f, 0.44f) * (0.8f + 0.25f * n + 0.12f * slab);
  return mix(c, Vec::Constant(0.22f), seam * 0.8f);
}

// Facades: floors of windows on a wall; the window grid comes from the part's pattern.
Vec facade(const SurfacePoint& s, const Vec& sky_reflection) {
  const Part& part = *s.part;
  const Vec& n = s.local_normal;
  const float v = s.local.z() + part.half.z();  // height above the ground
  const bool side_face = std::abs(n.x()) > std::abs(n.y());
  const float u = side_face ? s.local.y() + part.half.y() : s.local.x() + part.half.x();
  const float width = side_face ? 2 * part.half.y() : 2 * part.half.x();
  const float floor_h = (part.pattern & 1023u) / 100.0f, column = ((part.pattern >> 10) & 1023u) / 100.0f;
  const uint32_t style = part.pattern >> 20;
  const float f = s.footprint;
  const float wall_noise = fractal_noise(s.local * 1.0f, 2.0f, 5, f, 31 + style);
  Vec wall = part.color * (0.78f + 0.4f * wall_noise);
  if (style == 1) wall *= 0.85f + 0.15f * band(positive_mod(v, 0.3f), 0.02f, 0.3f, f);  // brick courses
  const float ledge = band(positive_mod(v, floor_h), 0, 0.18f, f);
  wall = mix(wall, part.color * 0.6f, ledge * (v > floor_h * 0.9f ? 1.0f : 0.0f));
  if (std::abs(n.z()) > 0.5f) return part.color * 0.5f;

  const int floor_index = static_cast<int>(std::floor(v / floor_h));
  const int col_index = static_cast<int>(std::floor(u / column));
  const float fu = positive_mod(u, column) / column, fv = positive_mod(v, floor_h) / floor_h;
  float window = 0;
  if (u > 0.6f && u < width - 0.6f) {
    if (floor_index == 0) window = band(positive_mod(u, 2 * column) / (2 * column), 0.08f, 0.92f, f / (2 * column)) *
                                   band(fv, 0.12f, 0.8f, f / floor_h);
    else window = band(fu, 0.22f, 0.78f, f / column) * band(fv, 0.28f, 0.82f, f / floor_h);
  }
  if (window <= 0) return wall;
  const float cell = lattice_hash(col_index, floor_index, static_cast<int32_t>(part.pattern), 33);
  Vec glass = Vec(0.06f, 0.08f, 0.11f) + Vec(0.05f, 0.05f, 0.06f) * cell;
  if (cell > 0.85f) glass = Vec(0.75f, 0.6f, 0.35f) * (0.6f + 0.4f * cell);  // a lit room
  glass = mix(glass, sky_reflection * 0.5f, 0.25f);
  const float frame = 1.0f - band(fu, 0.25f, 0.75f, f / column) * band(fv, 0.31f, 0.79f, f / floor_h);
  glass = mix(glass, Vec::Constant(0.8f), floor_index > 0 ? frame * 0.8f : 0.0f);
  return mix(wall, glass, window);
}

Vec sign_face(const SurfacePoint& s) {
  const Part& part = *s.part;
  const Vec metal(0.45f, 0.45f, 0.47f);
  if (s.local_normal.x() > -0.5f) return metal;  // back and edges
  const float y = s.local.y() / part.half.y(), z = s.local.z() / part.half.z(), r = std::sqrt(y * y + z * z);
  const float f = s.footprint / part.half.y();
  const Vec white(0.85f, 0.85f, 0.85f), red(0.7f, 0.05f, 0.05f), blue(0.05f, 0.2f, 0.6f);
  switch (part.pattern) {
    case 0: return mix(metal, mix(white, red, band(r, 0.72f, 2.0f, f)), band(r, -1, 0.98f, f));
    case 1: return mix(metal, mix(blue, white, band(y, -0.12f, 0.12f, f) * band(z, -0.6f, 0.6f, f)), band(r, -1, 0.98f, f));
    case 2: {  // warning triangle, point up
      const float inside = band(z, -0.8f, 0.9f - 2.0f * std::abs(y), f);
      const float inner = band(z, -0.55f, 0.55f - 2.0f * std::abs(y), f);
      return mix(metal, mix(red, white, inner), inside);
    }
    default: return mix(blue, white, band(std::max(std::abs(y), std::abs(z)), -1, 0.4f, f));
  }
}

Vec tyre(const SurfacePoint& s) {
  const Part& part = *s.part;
  if (std::abs(s.local_normal.z()) < 0.5f) return part.color * (0.8f + 0.4f * fractal_noise(s.local, 0.05f, 2, s.footprint, 41));
  const float r = std::hypot(s.local.x(), s.local.y()) / part.half.x();
  const float angle = std::atan2(s.local.y(), s.local.x());
  const float spokes = 0.5f + 0.5f * std::cos(angle * 5.0f);
  const Vec rim = Vec(0.55f, 0.56f, 0.58f) * (0.6f + 0.4f * spokes);
  return mix(part.color, rim, band(r, -1, 0.62f, s.footprint / part.half.x()));
}

}  // namespace

Vec shade_sky(const Street& street, const Vec& d) {
  const float up = std::max(d.z(), 0.0f);
  Vec c = mix(street.light.horizon, street.light.zenith, std::sqrt(up));
  if (d.z() > 0.01f) {  // clouds on a plane 1 km up, fading towards the horizon
    const Vec on_plane = d * (1000.0f / d.z());
    const float n = fractal_noise(Vec(on_plane.x(), on_plane.y(), 0), 600.0f, 5, 1.0f, static_cast<uint32_t>(street.seed));
    const float cover = std::clamp((n - 0.5f) * 4.0f, 0.0f, 1.0f) * std::clamp(d.z() * 8.0f, 0.0f, 1.0f);
    c = mix(c, street.light.clouds, cover * 0.85f);
  }
  const float sun = d.dot(street.sun);
  if (sun > 0.9993f) c = Vec::Constant(1.0f);
  else if (sun > 0.98f) c = mix(c, Vec(1.0f, 0.97f, 0.9f), (sun - 0.98f) / 0.0193f * 0.5f);
  return c;
}

Vec shade_surface(const Street& street, const SurfacePoint& s) {
  const Vec reflect_dir = s.view - 2.0f * s.view.dot(s.normal) * s.normal;
  const Vec sky = shade_sky(street, reflect_dir);
  const Part* part = s.part;
  Vec albedo = Vec::Zero();
  bool emissive = false;
  switch (s.material) {
    case Material::Asphalt: albedo = asphalt(street, s); break;
    case Material::Sidewalk: albedo = sidewalk(s); break;
    case Material::Curb: albedo = Vec(0.55f, 0.55f, 0.53f) * (0.8f + 0.3f * fractal_noise(s.street, 0.5f, 4, s.footprint, 51)); break;
    case Material::Facade: albedo = facade(s, sky); break;
    case Material::Roof: albedo = part->color * (0.7f + 0.5f * fractal_noise(s.local, 1.0f, 4, s.footprint, 52)); break;
    case Material::Foliage: {
      const float clumps = fractal_noise(s.local, 0.9f, 5, s.footprint, 53);
      const float leaves = fractal_noise(s.local, 0.15f, 3, s.footprint, 54);
      albedo = part->color * (0.35f + 1.1f * clumps * (0.6f + 0.8f * leaves));
      break;
    }
    case Material::Bark: {
      const Vec stretched(s.local.x() * 6.0f, s.local.y() * 6.0f, s.local.z() * 0.7f);
      albedo = part->color * (0.6f + 0.7f * fractal_noise(stretched, 0.5f, 3, s.footprint * 6.0f, 55));
      break;
    }
    case Material::Paint: {
      const float facing = std::abs(s.normal.dot(s.view));
      albedo = mix(part->color, sky, 0.08f + 0.3f * std::pow(1.0f - facing, 4.0f));
      break;
    }
    case Material::Glass: {
      const float facing = std::abs(s.normal.dot(s.view));
      albedo = mix(part->color, sky * 0.7f, 0.2f + 0.6f * std::pow(1.0f - facing, 3.0f));
      emissive = true;  // reflections carry their own light
      break;
    }
    case Material::Tyre: albedo = tyre(s); break;
    case Material::HeadLight:
    case Material::TailLight: albedo = part->color; emissive = true; break;
    case Material::Skin:
    case Material::Hair:
    case Material::Cloth:
    case Material::Metal:
      albedo = part->color * (0.8f + 0.35f * fractal_noise(s.local, 0.12f, 3, s.footprint, 56)); break;
    case Material::Housing: albedo = part->color; break;
    case Material::LampRed:
    case Material::LampAmber:
    case Material::LampGreen: {
      const Vec lit = s.material == Material::LampRed ? Vec(1.0f, 0.12f, 0.05f)
                      : s.material == Material::LampAmber ? Vec(1.0f, 0.6f, 0.05f) : Vec(0.1f, 1.0f, 0.45f);
      albedo = part->pattern ? lit : lit * 0.12f;
      emissive = true;
      break;
    }
    case Material::SignFace: albedo = sign_face(s); break;
  }
  Vec color = albedo;
  if (!emissive) {
    const float sun = s.sunlit ? std::max(0.0f, s.normal.dot(street.sun)) : 0.0f;
    const float sky_light = 0.42f + 0.18f * s.normal.z();
    color = albedo.cwiseProduct(street.light.sun_color * (street.light.sun_strength * sun) + street.light.horizon * sky_light);
  }
  const float haze = 1.0f - std::exp(-s.distance / kHazeDistance);
  return mix(color, street.light.horizon, haze);
}

unsigned char encode_srgb(float linear) {
  const float v = std::pow(std::clamp(linear, 0.0f, 1.0f), 1.0f / 2.2f);
  return static_cast<unsigned char>(v * 255.0f + 0.5f);
}

}  // namespace lfg::synth
