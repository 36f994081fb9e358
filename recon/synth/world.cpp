// Ray casting of the synthetic street: poses the objects at a time, culls them per screen tile and
// writes one exact ground-truth sample per pixel.
#include "recon/synth/world.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "recon/error.h"
#include "recon/synth/ray_cast.h"
#include "recon/synth/shading.h"
#include "recon/synth/shadows.h"
#include "recon/synth/street.h"
#include "recon/thread_count.h"

namespace lfg {
namespace {

using synth::Mat3;
using synth::Material;
using synth::Nearest;
using synth::Object;
using synth::Part;
using synth::PosedObject;
using synth::Ray;
using synth::Street;
using synth::Vec3;

constexpr float kHorizontalFov = 75.0f * 3.14159265f / 180.0f;
constexpr float kNearDepth = 0.05f;
constexpr int kTile = 8;  // pixels per side of a culling tile

// World axes (OpenCV-like: x right, y down, z along the road) from street axes (X along, Y left, Z up).
const Mat3 kWorldFromStreet = (Mat3() << 0, -1, 0, 0, 0, -1, 1, 0, 0).finished();

struct Camera {
  Vec3 center;  // street frame
  Mat3 axes;    // columns: camera x (right), y (down), z (forward) in the street frame
};

Camera camera_at(const synth::EgoPath& ego, double t) {
  const float h = ego.heading(t), p = ego.pitch;
  const Vec3 forward(std::cos(h) * std::cos(p), std::sin(h) * std::cos(p), -std::sin(p));
  const Vec3 right(std::sin(h), -std::cos(h), 0);
  Camera c;
  c.center = Vec3(ego.x(t), ego.y(t), ego.camera_height);
  c.axes.col(0) = right;
  c.axes.col(1) = forward.cross(right);
  c.axes.col(2) = forward;
  return c;
}

struct TileEntry {
  float near_depth;  // smallest camera depth of the object's bounds: no hit of it can be nearer
  int object;
};

// Per tile of the image, the objects whose bounds may cover it, nearest bounds first, so tracing
// can stop at the first object whose bounds lie beyond the nearest hit so far.
std::vector<std::vector<TileEntry>> cull_into_tiles(const std::vector<PosedObject>& posed, const Camera& cam,
                                                    const Intrinsics& k, int width, int height) {
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  std::vector<std::vector<TileEntry>> tiles(static_cast<size_t>(tiles_x) * tiles_y);
  for (size_t i = 0; i < posed.size(); ++i) {
    const PosedObject& p = posed[i];
    float u0 = 1e9f, u1 = -1e9f, v0 = 1e9f, v1 = -1e9f, near_depth = 1e9f;
    int behind = 0;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? p.object->bounds_max.x() : p.object->bounds_min.x(),
                        (c & 2) ? p.object->bounds_max.y() : p.object->bounds_min.y(),
                        (c & 4) ? p.object->bounds_max.z() : p.object->bounds_min.z());
      const Vec3 q = cam.axes.transpose() * (p.position + p.rotation * corner - cam.center);
      near_depth = std::min(near_depth, q.z());
      if (q.z() < kNearDepth) {
        ++behind;
        continue;
      }
      const float u = k.fx * q.x() / q.z() + k.cx, v = k.fy * q.y() / q.z() + k.cy;
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
    if (behind == 8 || near_depth >= synth::kDrawDistance) continue;
    if (behind > 0) u0 = v0 = -1e9f, u1 = v1 = 1e9f;  // straddles the camera plane: any tile may see it
    const int tx0 = std::max(0, static_cast<int>(std::floor((u0 - 1) / kTile)));
    const int tx1 = std::min(tiles_x - 1, static_cast<int>(std::floor(std::min(u1 + 1, 1e8f) / kTile)));
    const int ty0 = std::max(0, static_cast<int>(std::floor((v0 - 1) / kTile)));
    const int ty1 = std::min(tiles_y - 1, static_cast<int>(std::floor(std::min(v1 + 1, 1e8f) / kTile)));
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx)
        tiles[static_cast<size_t>(ty) * tiles_x + tx].push_back({near_depth, static_cast<int>(i)});
  }
  for (auto& tile : tiles)
    std::sort(tile.begin(), tile.end(), [](const TileEntry& a, const TileEntry& b) {
      return a.near_depth < b.near_depth || (a.near_depth == b.near_depth && a.object < b.object);
    });
  return tiles;
}

void vary_light(Street& street, uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x119B7D5ull);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  constexpr float kDegree = 3.14159265f / 180.0f;
  const float elevation = (5.0f + 55.0f * unit(rng)) * kDegree;
  const float azimuth = std::atan2(street.sun.y(), street.sun.x());
  street.sun = Vec3(std::cos(azimuth) * std::cos(elevation), std::sin(azimuth) * std::cos(elevation), std::sin(elevation));
  synth::Lighting& l = street.light;
  const float low = std::clamp(1.0f - elevation / (30.0f * kDegree), 0.0f, 1.0f);  // 1 at the horizon, 0 above 30 deg
  l.sun_color = Vec3(1.0f, 0.95f - 0.25f * low, 0.85f - 0.45f * low);
  l.sun_strength = 0.85f * (1.0f - 0.35f * low);
  l.horizon = Vec3(0.72f + 0.2f * low, 0.80f, 0.90f - 0.15f * low);
  if (unit(rng) < 0.25f) {  // overcast
    const float grey = 0.55f + 0.25f * unit(rng);
    l.horizon = Vec3(grey, grey, grey + 0.03f);
    l.zenith = Vec3(grey - 0.1f, grey - 0.1f, grey - 0.05f);
    l.clouds = Vec3(grey + 0.05f, grey + 0.05f, grey + 0.06f);
    l.sun_strength = 0.15f;
  }
}

}  // namespace

struct SynthWorld::Impl {
  SynthOptions options;
  Street street;
  Intrinsics k;
  Vec3 origin;  // street-frame position of the world origin (ground under the first camera)
  std::vector<SynthObject> objects;

  Vec3 to_world(const Vec3& street_point) const { return kWorldFromStreet * (street_point - origin); }
};

SynthWorld::SynthWorld(const SynthOptions& options) : impl_(std::make_unique<Impl>()) {
  if (options.frames <= 0) throw Error("synthetic clip: frames must be positive (got " + std::to_string(options.frames) + ")");
  if (options.width <= 0 || options.height <= 0)
    throw Error("synthetic clip: size must be positive (got " + std::to_string(options.width) + "x" +
                std::to_string(options.height) + ")");
  if (!(options.hz > 0)) throw Error("synthetic clip: hz must be positive");
  Impl& m = *impl_;
  m.options = options;
  const double duration = options.frames / options.hz;
  m.street = synth::build_street(options.seed, duration);
  float fov = kHorizontalFov;
  if (options.vary_camera) {
    std::mt19937_64 rng(options.seed ^ 0xCA3E7A5EED5ull);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    constexpr float kDegree = 3.14159265f / 180.0f;
    fov = (60.0f + 35.0f * unit(rng)) * kDegree;
    m.street.ego.camera_height = 1.2f + 0.8f * unit(rng);
    m.street.ego.pitch = (-1.0f + 6.0f * unit(rng)) * kDegree;
  }
  if (options.vary_light) vary_light(m.street, options.seed);
  const float f = 0.5f * options.width / std::tan(fov / 2);
  m.k = Intrinsics{f, f, 0.5f * (options.width - 1), 0.5f * (options.height - 1)};
  m.origin = Vec3(m.street.ego.x(0), m.street.ego.y(0), 0);
  for (const Object& o : m.street.objects) m.objects.push_back(o.info);
}

SynthWorld::~SynthWorld() = default;
SynthWorld::SynthWorld(SynthWorld&&) noexcept = default;
SynthWorld& SynthWorld::operator=(SynthWorld&&) noexcept = default;

const SynthOptions& SynthWorld::options() const { return impl_->options; }
Intrinsics SynthWorld::intrinsics() const { return impl_->k; }

const std::vector<SynthObject>& SynthWorld::objects() const { return impl_->objects; }

Eigen::Matrix4f SynthWorld::camera_pose(double time) const {
  const Camera c = camera_at(impl_->street.ego, time);
  Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
  pose.topLeftCorner<3, 3>() = kWorldFromStreet * c.axes;
  pose.topRightCorner<3, 1>() = impl_->to_world(c.center);
  return pose;
}

SynthHit SynthWorld::trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, double time) const {
  const Impl& m = *impl_;
  const Vec3 unit = direction.normalized();
  const Ray ray{kWorldFromStreet.transpose() * origin + m.origin, kWorldFromStreet.transpose() * unit};
  const auto posed = pose_objects(m.street, time);
  Nearest best;
  best.t = synth::kDrawDistance * 2;  // a unit ray: distance, not depth; generous for tests
  trace_ground(ray, 1e-3f, best);
  for (size_t i = 0; i < posed.size(); ++i) trace_object(posed[i], static_cast<int>(i), ray, 1e-3f, best);
  SynthHit hit;
  if (!best.ground && best.object < 0) return hit;
  hit.sky = false;
  hit.distance = best.t;
  hit.point = m.to_world(ray.origin + best.t * ray.direction);
  if (best.ground) {
    hit.semantic = best.ground_material == Material::Asphalt ? SemanticClass::Road : SemanticClass::Background;
  } else {
    const PosedObject& p = posed[best.object];
    hit.semantic = p.parts[best.part].semantic;
    hit.instance = p.object->info.instance;
    hit.moving = p.object->info.moving;
  }
  return hit;
}

PredictedFrame SynthWorld::render_frame(int frame) const {
  const Impl& m = *impl_;
  const int w = m.options.width, h = m.options.height;
  const double time = frame_time(frame);
  const Camera cam = camera_at(m.street.ego, time);
  const auto posed = pose_objects(m.street, time);
  const auto tiles = cull_into_tiles(posed, cam, m.k, w, h);
  const synth::SunShadows shadows(posed, m.street.sun, cam.center.x() - 60.0f, cam.center.x() + synth::kDrawDistance + 40.0f);
  const int tiles_x = (w + kTile - 1) / kTile;

  PredictedFrame out;
  out.window = 0;
  out.frame_index = frame;
  out.time = time;
  out.cam_to_world = camera_pose(time);
  out.intrinsics = m.k;
  const size_t n = static_cast<size_t>(w) * h;
  out.local_points.resize(n * 3);
  out.confidence.resize(n);
  out.semantics.assign(n * kNumClasses, 0.0f);
  out.motion.resize(n);
  out.instance.resize(n);
  out.image.resize(n * 3);

  auto render_row = [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t px = static_cast<size_t>(y) * w + x;
      const Vec3 dir_cam((x - m.k.cx) / m.k.fx, (y - m.k.cy) / m.k.fy, 1.0f);
      const Ray ray{cam.center, cam.axes * dir_cam};
      Nearest best;
      best.t = synth::kDrawDistance;
      trace_ground(ray, kNearDepth, best);
      for (const TileEntry& e : tiles[static_cast<size_t>(y / kTile) * tiles_x + x / kTile]) {
        if (e.near_depth >= best.t) break;
        trace_object(posed[e.object], e.object, ray, kNearDepth, best);
      }
      const float ray_length = ray.direction.norm();
      const Vec3 view = ray.direction / ray_length;
      Vec3 color;
      SemanticClass semantic = SemanticClass::Sky;
      int32_t instance = 0;
      bool moving = false;
      if (!best.ground && best.object < 0) {
        color = synth::shade_sky(m.street, view);
      } else {
        synth::SurfacePoint s;
        s.street = ray.origin + best.t * ray.direction;
        s.normal = best.normal;
        s.view = view;
        s.distance = best.t * ray_length;
        s.footprint = s.distance / m.k.fx / std::max(std::abs(view.dot(best.normal)), 0.05f);
        if (best.ground) {
          s.material = best.ground_material;
          s.local = s.street;
          s.local_normal = best.normal;
          semantic = best.ground_material == Material::Asphalt ? SemanticClass::Road : SemanticClass::Background;
        } else {
          const PosedObject& p = posed[best.object];
          const Part& part = p.parts[best.part];
          s.material = part.material;
          s.part = &part;
          s.local = best.local;
          s.local_normal = best.local_normal;
          semantic = part.semantic;
          instance = p.object->info.instance;
          moving = p.object->info.moving;
        }
        s.sunlit = best.normal.dot(m.street.sun) > 0 && !shadows.in_shadow(s.street, best.normal);
        color = synth::shade_surface(m.street, s);
      }
      const float depth = best.ground || best.object >= 0 ? best.t : kSkyDepth;
      for (int c = 0; c < 3; ++c) {
        out.local_points[px * 3 + c] = dir_cam[c] * depth;
        out.image[px * 3 + c] = synth::encode_srgb(color[c]);
      }
      out.confidence[px] = semantic == SemanticClass::Sky ? 0.0f : 1.0f;
      out.semantics[px * kNumClasses + static_cast<int>(semantic)] = 1.0f;
      out.motion[px] = moving ? 1.0f : 0.0f;
      out.instance[px] = instance;
    }
  };
  // Rows are independent, so splitting them over threads cannot change the result.
  const int threads = std::min(usable_threads(std::max(1, m.options.threads)), h);
  if (threads == 1) {
    for (int y = 0; y < h; ++y) render_row(y);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        for (int y = t; y < h; y += threads) render_row(y);
      });
    for (auto& th : pool) th.join();
  }
  update_world_points(out);
  return out;
}

SynthClip render_synthetic_clip(const SynthOptions& options) {
  SynthWorld world(options);
  SynthClip clip;
  clip.K = world.intrinsics();
  clip.objects = world.objects();
  Prediction& gt = clip.gt;
  gt.kind = Prediction::Kind::GroundTruth;
  gt.width = options.width;
  gt.height = options.height;
  gt.observed = options.frames;
  gt.future = 0;
  gt.model = "lfg4d synth";
  nlohmann::json recorded{{"seed", options.seed}, {"frames", options.frames}, {"hz", options.hz},
                          {"width", options.width}, {"height", options.height}};
  if (options.vary_camera) recorded["vary_camera"] = true;
  if (options.vary_light) recorded["vary_light"] = true;
  gt.options = recorded.dump();
  gt.frames.reserve(options.frames);
  for (int i = 0; i < options.frames; ++i) {
    gt.frames.push_back(world.render_frame(i));
    clip.frames.push_back(cv::Mat(options.height, options.width, CV_8UC3, gt.frames.back().image.data()).clone());
  }
  return clip;
}

}  // namespace lfg
