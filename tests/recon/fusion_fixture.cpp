#include "tests/recon/fusion_fixture.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>

#include "recon/fusion/sim3.h"
#include "recon/semantics.h"

namespace lfg::test {
namespace {

constexpr float kGroundHalfWidth = 15, kGroundFar = 60, kSky = 1000;

// Slab test: distance along the ray to the box, or infinity.
float hit_box(const Eigen::Vector3f& o, const Eigen::Vector3f& d, const Eigen::Vector3f& c, const Eigen::Vector3f& h) {
  float t0 = 0, t1 = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    const float inv = 1.0f / d[a];
    float ta = (c[a] - h[a] - o[a]) * inv, tb = (c[a] + h[a] - o[a]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<float>::infinity();
  }
  return t0 > 0 ? t0 : std::numeric_limits<float>::infinity();
}

float box_distance(const Eigen::Vector3f& p, const Eigen::Vector3f& c, const Eigen::Vector3f& h) {
  const Eigen::Vector3f q = (p - c).cwiseAbs() - h;
  const float outside = q.cwiseMax(0.0f).norm();
  const float inside = std::min(q.maxCoeff(), 0.0f);
  return std::abs(outside + inside);
}

}  // namespace

FixtureScene::FixtureScene() {
  boxes = {
      {{-3.0f, -0.8f, 14}, {0.9f, 0.8f, 2.0f}, {0, 0, 0}, 1, 1},    // parked car
      {{6.0f, -3.0f, 26}, {2.0f, 3.0f, 4.0f}, {0, 0, 0}, 6, 2},     // building
      {{-7.0f, -2.5f, 30}, {2.0f, 2.5f, 3.0f}, {0, 0, 0}, 6, 3},    // building
      {{1.0f, -0.75f, 12}, {0.9f, 0.75f, 2.0f}, {0, 0, 8}, 1, 4},   // car driving ahead, pulling away
      {{-4.0f, -0.9f, 20}, {0.4f, 0.9f, 0.4f}, {3, 0, 0}, 2, 5},    // pedestrian crossing
  };
}

Eigen::Matrix4f FixtureScene::camera(double t) const {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  const float s = static_cast<float>(t);
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisf(turn_rate * s, Eigen::Vector3f::UnitY()).toRotationMatrix();
  m.topRightCorner<3, 1>() = Eigen::Vector3f(drift * s * s, -1.5f, speed * s);
  return m;
}

Prediction FixtureScene::render() const {
  Prediction p;
  p.kind = Prediction::Kind::GroundTruth;
  p.width = width;
  p.height = height;
  p.observed = frames;
  p.future = 0;
  const size_t n = p.pixels();
  for (int k = 0; k < frames; ++k) {
    const double t = k / hz;
    PredictedFrame f;
    f.frame_index = k;
    f.time = t;
    f.cam_to_world = camera(t);
    f.intrinsics = K;
    f.local_points.resize(3 * n);
    f.confidence.assign(n, 1.0f);
    f.semantics.assign(n * kNumClasses, 0.0f);
    f.motion.assign(n, 0.0f);
    f.instance.assign(n, 0);
    f.image.assign(3 * n, 0);
    const Eigen::Matrix3f r = f.cam_to_world.topLeftCorner<3, 3>();
    const Eigen::Vector3f o = f.cam_to_world.topRightCorner<3, 1>();
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        const Eigen::Vector3f ray_cam((x - K.cx) / K.fx, (y - K.cy) / K.fy, 1.0f);
        const Eigen::Vector3f d = r * ray_cam;
        float best = std::numeric_limits<float>::infinity();
        const FixtureBox* hit = nullptr;
        for (const auto& b : boxes) {
          const float s = hit_box(o, d, b.center(t), b.half);
          if (s < best) {
            best = s;
            hit = &b;
          }
        }
        bool ground = false;
        if (d.y() > 0) {
          const float s = -o.y() / d.y();
          const Eigen::Vector3f g = o + s * d;
          if (s < best && std::abs(g.x()) < kGroundHalfWidth && g.z() < kGroundFar) {
            best = s;
            hit = nullptr;
            ground = true;
          }
        }
        uint8_t label = static_cast<uint8_t>(SemanticClass::Sky);
        std::array<uint8_t, 3> rgb{90, 140, 220};
        float depth = kSky;
        if (std::isfinite(best)) {
          depth = best;  // ray_cam has z = 1, so the ray parameter is the depth
          const Eigen::Vector3f w = o + best * d;
          if (ground) {
            label = static_cast<uint8_t>(SemanticClass::Road);
            const bool check = (static_cast<int>(std::floor(w.x())) + static_cast<int>(std::floor(w.z()))) & 1;
            rgb = check ? std::array<uint8_t, 3>{70, 70, 80} : std::array<uint8_t, 3>{110, 110, 120};
          } else {
            label = hit->label;
            f.instance[i] = hit->instance;
            f.motion[i] = hit->moving() ? 1.0f : 0.0f;
            rgb = {static_cast<uint8_t>(40 * hit->instance), 200, static_cast<uint8_t>(255 - 40 * hit->instance)};
          }
        } else {
          f.confidence[i] = 0;
        }
        f.semantics[i * kNumClasses + label] = 1;
        Eigen::Map<Eigen::Vector3f>(&f.local_points[3 * i]) = depth * ray_cam;
        std::copy(rgb.begin(), rgb.end(), f.image.begin() + 3 * i);
      }
    update_world_points(f);
    p.frames.push_back(std::move(f));
  }
  return p;
}

float FixtureScene::static_surface_distance(const Eigen::Vector3f& p) const {
  float d = std::abs(p.y());
  for (const auto& b : boxes)
    if (!b.moving()) d = std::min(d, box_distance(p, b.center0, b.half));
  return d;
}

Prediction cut_into_windows(const Prediction& gt, const WindowCut& cut, std::vector<Eigen::Matrix4f>* window_to_truth) {
  Prediction out;
  out.kind = Prediction::Kind::Prediction;
  out.width = gt.width;
  out.height = gt.height;
  out.observed = cut.size;
  out.future = cut.future;
  const int frames = static_cast<int>(gt.frames.size());
  std::vector<int> starts;
  for (int s = 0; s + cut.size <= frames; s += cut.stride) starts.push_back(s);
  if (starts.empty() || starts.back() + cut.size < frames) starts.push_back(std::max(0, frames - cut.size));
  std::mt19937 rng(cut.seed);
  std::uniform_real_distribution<float> u(-1, 1);
  std::normal_distribution<float> normal(0, 1);
  std::uniform_real_distribution<float> unit(0, 1);
  const size_t n = gt.pixels();
  for (size_t w = 0; w < starts.size(); ++w) {
    fusion::Sim3 s;
    s.scale = std::exp(std::log(2.0) * u(rng));
    s.rotation = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    s.translation = Eigen::Vector3d(5 * u(rng), 5 * u(rng), 5 * u(rng));
    if (window_to_truth) window_to_truth->push_back(s.matrix());
    const fusion::Sim3 inv = s.inverse();
    const int last_observed = starts[w] + cut.size - 1;
    for (int k = starts[w]; k < std::min(frames, starts[w] + cut.size + cut.future); ++k) {
      PredictedFrame f = gt.frames[k];
      f.window = static_cast<int>(w);
      f.is_future = k > last_observed;
      f.predicted_from = f.is_future ? gt.frames[last_observed].frame_index : -1;
      f.instance.clear();
      f.cam_to_world = inv.apply_to_pose(f.cam_to_world);
      for (size_t i = 0; i < n; ++i) {
        Eigen::Map<Eigen::Vector3f> l(&f.local_points[3 * i]);
        l /= static_cast<float>(s.scale);
        if (f.confidence[i] == 0) continue;  // sky keeps its placeholder depth
        if (cut.depth_noise > 0) l += cut.depth_noise * l.z() * Eigen::Vector3f(normal(rng), normal(rng), normal(rng));
        if (cut.outlier_fraction > 0 && unit(rng) < cut.outlier_fraction) l *= 0.3f + 2.7f * unit(rng);
      }
      update_world_points(f);
      out.frames.push_back(std::move(f));
    }
  }
  return out;
}

double trajectory_ate(const std::vector<std::pair<int, Eigen::Vector3f>>& estimate, const Prediction& gt) {
  std::map<int, Eigen::Vector3d> truth;
  for (const auto& f : gt.frames) truth[f.frame_index] = f.cam_to_world.topRightCorner<3, 1>().cast<double>();
  std::vector<Eigen::Vector3d> src, dst;
  for (const auto& [index, c] : estimate)
    if (truth.count(index)) {
      src.push_back(c.cast<double>());
      dst.push_back(truth[index]);
    }
  fusion::Sim3 s;
  if (!fusion::umeyama(src, dst, nullptr, true, s)) return std::numeric_limits<double>::infinity();
  double sum = 0;
  for (size_t i = 0; i < src.size(); ++i) sum += (s(src[i]) - dst[i]).squaredNorm();
  return std::sqrt(sum / src.size());
}

std::vector<std::pair<int, Eigen::Vector3f>> observed_centres(const Scene4D& scene) {
  std::vector<std::pair<int, Eigen::Vector3f>> out;
  for (const auto& c : scene.cameras)
    if (!c.is_future) out.emplace_back(c.frame_index, c.cam_to_world.topRightCorner<3, 1>());
  return out;
}

fusion::Sim3 scene_to_truth(const Scene4D& scene, const std::vector<Eigen::Matrix4f>& window_to_truth) {
  return fusion::Sim3::from_matrix(window_to_truth.at(0)) * fusion::Sim3::from_matrix(scene.windows.at(0).window_to_world).inverse();
}

}  // namespace lfg::test
