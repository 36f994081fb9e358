#include "recon/fusion/road_travel.h"

#include <spdlog/spdlog.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/clip_camera.h"
#include "recon/fusion/dense_flow.h"
#include "recon/gray_image.h"
#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

using Vector8d = Eigen::Matrix<double, 8, 1>;

struct RoadPixel {
  Eigen::Vector3d ray;   // camera a, z = 1
  Eigen::Vector2d seen;  // in frame b
};

Eigen::Vector3d ray_of(const Eigen::Vector2d& pixel, const Intrinsics& k) {
  return {(pixel.x() - k.cx) / k.fx, (pixel.y() - k.cy) / k.fy, 1};
}

// The motion (R, T) and plane (NORMAL, HEIGHT) moved by D: D's first three entries add to T, the next
// two turn the normal within its tangent plane (E1, E2), the last three turn R (axis times angle).
struct Motion {
  Eigen::Matrix3d r;
  Eigen::Vector3d t, normal;
  Motion moved(const Vector8d& d, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) const {
    const Eigen::Vector3d w = d.tail<3>();
    const double angle = w.norm();
    return {angle > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(angle, w / angle) * r) : r, t + d.head<3>(),
            (normal + d(3) * e1 + d(4) * e2).normalized()};
  }
};

// The reprojection error in frame b of a road pixel of frame a; false where its ray misses the plane
// or its point lands behind camera b.
bool reprojection(const RoadPixel& p, const Intrinsics& k, const Motion& m, double height, Eigen::Vector2d& error) {
  const double along = m.normal.dot(p.ray);
  if (!(along < 0)) return false;
  const Eigen::Vector3d y = m.r * (-height / along * p.ray) + m.t;
  if (!(y.z() > 1e-3 * height)) return false;
  error = {k.fx * y.x() / y.z() + k.cx - p.seen.x(), k.fy * y.y() / y.z() + k.cy - p.seen.y()};
  return true;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Where camera b sees a point of frame a at PIXEL if it lies on the plane and the camera moved by M;
// a point beyond MAX_DEPTH (or above the horizon) at infinity, where the rotation alone moves it.
cv::Point2f landing(const Eigen::Vector2d& pixel, const Intrinsics& k, const Motion& m, double plane_height, double max_depth) {
  const Eigen::Vector3d ray = ray_of(pixel, k);
  const double along = m.normal.dot(ray);
  const double z = along < 0 ? -plane_height / along : std::numeric_limits<double>::infinity();
  const Eigen::Vector3d seen = z <= max_depth ? Eigen::Vector3d(m.r * (z * ray) + m.t) : Eigen::Vector3d(m.r * ray);
  if (!(seen.z() > 0)) return {-1, -1};
  return {static_cast<float>(k.fx * seen.x() / seen.z() + k.cx), static_cast<float>(k.fy * seen.y() / seen.z() + k.cy)};
}

// The road pixels whose flow can be trusted: the SHARE of them with the most texture in both directions
// (Shi-Tomasi's smaller eigenvalue). Blank asphalt and a solid lane line along the travel read as
// standing still to any flow (the highway's road tracks did: docs/street-student.md), which would
// shorten the travel instead of measuring it.
std::vector<uint8_t> textured_road(const cv::Mat& gray, const std::vector<uint8_t>& classes, double share) {
  constexpr uint8_t kRoad = static_cast<uint8_t>(SemanticClass::Road);
  cv::Mat eigen;
  cv::cornerMinEigenVal(gray, eigen, 5, 3);
  std::vector<float> road;
  for (size_t i = 0; i < classes.size(); ++i)
    if (classes[i] == kRoad) road.push_back(eigen.at<float>(static_cast<int>(i)));
  std::vector<uint8_t> use(classes.size(), 0);
  if (road.empty()) return use;
  auto at = road.begin() + static_cast<long>((1 - share) * static_cast<double>(road.size() - 1));
  std::nth_element(road.begin(), at, road.end());
  const float floor = std::max(*at, 1e-6f);
  for (size_t i = 0; i < classes.size(); ++i) use[i] = classes[i] == kRoad && eigen.at<float>(static_cast<int>(i)) >= floor;
  return use;
}

// The road's matches from frame a to frame b: OpenCV's DIS flow (dense_flow.h) of the USE pixels,
// guided by where M puts each pixel on the plane (the rotation alone beyond it): a near road pixel
// moves tens of pixels a frame, further than DIS's coarse-to-fine search follows blank asphalt.
std::vector<RoadMatch> road_matches(const cv::Mat& gray_a, const cv::Mat& gray_b, const std::vector<uint8_t>& use,
                                    const Intrinsics& k, const Motion& m, double plane_height, double max_depth) {
  const int w = gray_a.cols, h = gray_a.rows;
  cv::Mat guide(h, w, CV_32FC2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) guide.at<cv::Point2f>(y, x) = landing({x, y}, k, m, plane_height, max_depth);
  const FlowField flow = guided_flow(gray_a, gray_b, guide);
  std::vector<RoadMatch> matches;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!use[static_cast<size_t>(y) * w + x] || !flow.valid.at<uint8_t>(y, x)) continue;
      const cv::Vec2f f = flow.flow.at<cv::Vec2f>(y, x);
      matches.push_back({Eigen::Vector2d(x, y), Eigen::Vector2d(x + f[0], y + f[1])});
    }
  return matches;
}

std::vector<uint8_t> depth_kept(const PredictedFrame& f) {
  std::vector<uint8_t> keep(f.local_points.size() / 3);
  for (size_t i = 0; i < keep.size(); ++i) keep[i] = f.local_points[i * 3 + 2] > 0;
  return keep;
}

Eigen::Vector3f centre(const PredictedFrame& f) { return f.cam_to_world.topRightCorner<3, 1>(); }

// The road's travel over the poses' for one window's observed frames, NaN where no pair of them
// shows enough road; the flow's first guide is the poses' travel times START.
double window_factor(const std::vector<PredictedFrame*>& observed, int width, int height, const Intrinsics& camera,
                     double start, const RoadTravelOptions& o, int& flows) {
  const size_t n = static_cast<size_t>(width) * height;
  double road = 0, poses = 0;
  std::vector<uint8_t> classes(n);
  for (size_t k = 0; k + 1 < observed.size(); ++k) {
    const PredictedFrame& a = *observed[k];
    const PredictedFrame& b = *observed[k + 1];
    if (!a.has_semantics() || a.image.size() != 3 * n || b.image.size() != 3 * n) continue;
    for (size_t i = 0; i < n; ++i) classes[i] = a.label(i);
    const FrameRoad frame = frame_road(a.local_points, classes.data(), width, height, o.ground);
    const Intrinsics k_a = camera.valid() ? camera : fit_intrinsics(a.local_points, width, height);
    if (!frame.plane.ok || !k_a.valid()) continue;
    const cv::Mat gray_a = gray_image(a, width, height), gray_b = gray_image(b, width, height);
    const std::vector<uint8_t> use = textured_road(gray_a, classes, o.textured_share);
    const Eigen::Matrix4d a_to_b = (b.cam_to_world.inverse() * a.cam_to_world).cast<double>();
    // The first pass's flow is guided by the refined poses on the model's plane, each later one by the
    // last pass's motion.
    RoadMotion motion;
    motion.r = a_to_b.topLeftCorner<3, 3>();
    motion.t = start * a_to_b.topRightCorner<3, 1>();
    motion.normal = frame.plane.normal;
    GroundFit plane = frame.plane;
    // The translation alone first, on the model's plane and the refined rotation, until it settles (the
    // refined travel can be a twentieth of the truth: the highway's), then all eight.
    for (int pass = 0, full = 0; pass < o.max_passes && full < o.passes; ++pass) {
      plane.normal = motion.normal;
      const Motion start{motion.r, motion.t, motion.normal};
      const std::vector<RoadMatch> matches =
          road_matches(gray_a, gray_b, use, k_a, start, plane.height, o.max_distance_over_height * plane.height);
      const double before = motion.t.norm();
      ++flows;
      motion = road_motion(matches, k_a, motion.r, motion.t, plane, o, full > 0 ? RoadUnknowns::All : RoadUnknowns::Translation);
      if (!motion.ok) break;
      if (full > 0 || std::abs(motion.t.norm() - before) <= o.settled * motion.t.norm()) ++full;
    }
    spdlog::debug("road travel, frame {}: {} ({} road points, {:.2f} px), {:.3f} camera heights a frame against the poses' {:.3f}",
                  a.frame_index, motion.ok ? "measured" : "not measured", motion.points, motion.median_error_px,
                  motion.t.norm() / frame.plane.height, a_to_b.topRightCorner<3, 1>().norm() / frame.plane.height);
    if (!motion.ok) continue;
    // In units of the camera's height as the chain measures it, whose heights make the scene's metres
    // (metric_scale.h): the nearer road's plane that the flow starts from may sit 10 % higher or lower.
    const GroundFit unit = fit_ground(a, width, height, depth_kept(a), o.unit_plane);
    if (!unit.ok) continue;
    road += motion.t.norm() * unit.height / frame.plane.height;
    poses += a_to_b.topRightCorner<3, 1>().norm();
  }
  return poses > 0 ? road / poses : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

RoadMotion road_motion(const std::vector<RoadMatch>& matches, const Intrinsics& k, const Eigen::Matrix3d& r,
                       const Eigen::Vector3d& t, const GroundFit& plane, const RoadTravelOptions& o, RoadUnknowns unknowns) {
  const int solved = unknowns == RoadUnknowns::All ? 8 : 3;
  RoadMotion out;
  if (!plane.ok || !k.valid()) return out;
  const double max_depth = o.max_distance_over_height * plane.height;
  std::vector<RoadPixel> px;
  for (const RoadMatch& match : matches) {
    const Eigen::Vector3d ray = ray_of(match.a, k);
    const double along = plane.normal.dot(ray);
    if (!(along < 0) || -plane.height / along > max_depth) continue;  // above the horizon, or too far to tell
    px.push_back({ray, match.b});
  }
  if (static_cast<int>(px.size()) < o.min_points) return out;
  if (static_cast<int>(px.size()) > o.max_points) {  // evenly
    const size_t stride = (px.size() + o.max_points - 1) / o.max_points;
    size_t kept = 0;
    for (size_t i = 0; i < px.size(); i += stride) px[kept++] = px[i];
    px.resize(kept);
  }
  // Gauss-Newton over the plane's homography (R + t n^T / h: eight unknowns, the height the unit),
  // from the motion and plane given, Huber-weighted, forward-difference Jacobians.
  Motion m{r, t, plane.normal};
  std::vector<double> errors;
  for (int it = 0; it <= o.iterations; ++it) {
    const Eigen::Vector3d e1 = m.normal.unitOrthogonal(), e2 = m.normal.cross(e1);
    Eigen::Matrix<double, 8, 8> jtj = Eigen::Matrix<double, 8, 8>::Zero();
    Vector8d jte = Vector8d::Zero();
    errors.clear();
    for (const RoadPixel& p : px) {
      Eigen::Vector2d e;
      if (!reprojection(p, k, m, plane.height, e)) continue;
      errors.push_back(e.norm());
      if (it == o.iterations) continue;  // the last pass only measures the errors
      Eigen::Matrix<double, 2, 8> j = Eigen::Matrix<double, 2, 8>::Zero();
      bool inside = true;
      for (int c = 0; c < solved && inside; ++c) {
        Vector8d d = Vector8d::Zero();
        d(c) = c < 3 ? 1e-6 * plane.height : 1e-6;
        Eigen::Vector2d moved;
        inside = reprojection(p, k, m.moved(d, e1, e2), plane.height, moved);
        j.col(c) = (moved - e) / d(c);
      }
      if (!inside) continue;
      const double weight = errors.back() <= o.huber_pixels ? 1 : o.huber_pixels / errors.back();
      jtj += weight * j.transpose() * j;
      jte += weight * j.transpose() * e;
    }
    if (it == o.iterations) break;
    Vector8d step = Vector8d::Zero();
    step.head(solved) = -jtj.topLeftCorner(solved, solved).ldlt().solve(jte.head(solved));
    if (!step.allFinite()) return out;
    m = m.moved(step, e1, e2);
  }
  // A plane the flow turned away from the road (a car or a wall across the road's pixels, a blank road)
  // is no road's: no travel from this pair.
  const double tilt = std::acos(std::clamp(-m.normal.y(), -1.0, 1.0)) * 180 / M_PI;
  if (!m.t.allFinite() || static_cast<int>(errors.size()) < o.min_points || tilt > o.ground.max_tilt_deg) return out;
  out.ok = true;
  out.r = m.r;
  out.t = m.t;
  out.normal = m.normal;
  out.points = static_cast<int>(errors.size());
  out.median_error_px = median(errors);
  return out;
}

RoadTravelReport apply_road_travel(Prediction& p, const RoadTravelOptions& o) {
  const auto began = std::chrono::steady_clock::now();
  RoadTravelReport report;
  std::map<int, std::vector<PredictedFrame*>> windows;
  for (PredictedFrame& f : p.frames) windows[f.window].push_back(&f);
  const Intrinsics camera = clip_camera(p).intrinsics;
  std::map<int, std::vector<PredictedFrame*>> observed;
  for (auto& [w, frames] : windows)
    for (PredictedFrame* f : frames)
      if (!f->is_future) observed[w].push_back(f);
  // Windows are measured side by side (OpenCV's threads; DIS's own loops then run serially inside).
  auto measure = [&](int every, double start, std::map<int, double>& factors) {
    std::vector<int> asked;
    int k = 0;
    for (auto& [w, frames] : observed)
      if (frames.size() >= 2 && k++ % every == 0) asked.push_back(w);
    std::vector<double> found(asked.size());
    std::vector<int> flows(asked.size(), 0);
    cv::parallel_for_(cv::Range(0, static_cast<int>(asked.size())), [&](const cv::Range& range) {
      for (int i = range.start; i < range.end; ++i)
        found[i] = window_factor(observed.at(asked[i]), p.width, p.height, camera, start, o, flows[i]);
    });
    std::vector<double> measured;
    for (size_t i = 0; i < asked.size(); ++i) {
      factors[asked[i]] = found[i];
      report.flows += flows[i];
      if (std::isfinite(found[i]) && found[i] > 0) measured.push_back(found[i]);
    }
    return measured;
  };
  // Each pass of the flow about a guide recovers only part of the guide's error (DIS's smoothing keeps
  // the blank road about the guide), so a guide far short of the truth stops short of it: the highway's
  // refined travel is a twentieth of the road's, and measured from it the drive came out 195 m, from
  // the clip's own travel 231 m (of about 220). A first look at every fourth window gives that.
  std::map<int, double> first_look, factors;
  const double start = median(measure(o.first_look_every, 1, first_look));
  const std::vector<double> measured = measure(1, std::isfinite(start) && start > 0 ? start : 1, factors);
  for (const auto& [w, frames] : observed) report.windows += frames.size() >= 2;
  report.measured = static_cast<int>(measured.size());
  // A window that shows too little road (a car right ahead) takes the clip's median, so its travel is
  // not the one window left in the refinement's units.
  const double fallback = median(measured);
  report.factor.assign(windows.empty() ? 0 : windows.rbegin()->first + 1, std::numeric_limits<double>::quiet_NaN());
  for (auto& [w, factor] : factors) {
    report.factor[w] = factor;
    const double s = std::isfinite(factor) && factor > 0 ? factor : fallback;
    if (!(std::isfinite(s) && s > 0) || (s < o.min_change && s > 1 / o.min_change)) continue;
    ++report.changed;
    const PredictedFrame* first = nullptr;
    for (PredictedFrame* f : windows[w])
      if (!f->is_future && !first) first = f;
    const Eigen::Vector3f c0 = centre(*first);
    for (PredictedFrame* f : windows[w]) {
      f->cam_to_world.topRightCorner<3, 1>() = c0 + static_cast<float>(s) * (centre(*f) - c0);
      update_world_points(*f);
    }
  }
  nlohmann::json recorded = nlohmann::json::parse(p.options.empty() ? "{}" : p.options, nullptr, false);
  if (!recorded.is_object()) recorded = nlohmann::json::object();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  recorded["travel"] = "road";
  nlohmann::json factor = nlohmann::json::array();
  for (double f : report.factor) factor.push_back(std::isfinite(f) ? nlohmann::json(f) : nlohmann::json());
  // No seconds: the same prediction is the same file (DeviceCli compares them byte for byte).
  recorded["road_travel"] = {{"windows", report.windows}, {"measured", report.measured}, {"changed", report.changed},
                             {"flows", report.flows},     {"factor", factor}};
  p.options = recorded.dump();
  return report;
}

}  // namespace lfg::fusion
