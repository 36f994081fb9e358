#include "recon/pose/pose_refine.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/clip_camera.h"
#include "recon/error.h"
#include "recon/gray_image.h"

namespace lfg::pose {
namespace {

Eigen::Isometry3d rigid(const Eigen::Matrix4f& m) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.matrix() = m.cast<double>();
  return t;
}

// Where corners may be taken: not on pixels the motion head calls moving, nor on pixels of confidence
// exactly 0 (the black bars of --aspect pad, whose edges do not move with the scene; ground-truth sky),
// each grown by a few pixels so corners on their outlines go too.
cv::Mat static_mask(const PredictedFrame& f, int width, int height, const RefineOptions& o) {
  const size_t n = static_cast<size_t>(width) * height;
  const bool motion = o.mask_moving && f.motion.size() == n, confidence = f.confidence.size() == n;
  if (!motion && !confidence) return {};
  cv::Mat excluded(height, width, CV_8U);
  for (size_t i = 0; i < n; ++i)
    excluded.data[i] = (motion && f.motion[i] > 0.5f) || (confidence && f.confidence[i] == 0.0f) ? 255 : 0;
  cv::dilate(excluded, excluded, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  return 255 - excluded;
}

void scale_local_points(PredictedFrame& f, double s) {
  if (s == 1.0) return;
  for (float& v : f.local_points) v = static_cast<float>(v * s);
}

// The camera head's translations are in its own units, which need not be those of its depth (which the
// refined cameras take): on the highway clip the bundled model's head moved each window 12x (median) as
// far as the refined cameras did, so its predicted cameras, kept in the head's units, stood 3.5x as far
// from their window's last camera as the observed camera of the same frame (median; 0.27x in the refined
// units, 0.29x unrefined). The head's future motion is the same head's extrapolation, so it is put in the
// refined units by what the refinement measured of that head on this window's observed frames: the
// refined cameras' path length over the head's. A head that saw no motion predicts none: 1 then.
double head_travel_scale(const std::vector<Eigen::Isometry3d>& head, const std::vector<Eigen::Isometry3d>& refined) {
  double head_path = 0, refined_path = 0;
  for (size_t k = 1; k < head.size(); ++k) {
    head_path += (head[k].translation() - head[k - 1].translation()).norm();
    refined_path += (refined[k].translation() - refined[k - 1].translation()).norm();
  }
  return head_path > 0 ? refined_path / head_path : 1.0;
}

WindowRefinement refine_window(Prediction& p, const std::vector<PredictedFrame*>& window, int index,
                               const Intrinsics& known, const RefineOptions& o) {
  WindowRefinement r;
  r.window = index;
  std::vector<PredictedFrame*> observed, future;
  for (PredictedFrame* f : window) (f->is_future ? future : observed).push_back(f);
  if (observed.size() < 2) {
    r.reason = "fewer than two observed frames";
    return r;
  }
  const size_t pixels = p.pixels();
  for (const PredictedFrame* f : observed)
    if (f->image.size() != pixels * 3 || f->local_points.size() != pixels * 3) {
      r.reason = "frames without images";
      return r;
    }
  std::vector<cv::Mat> gray;
  std::vector<DepthMap> depth;
  std::vector<Eigen::Isometry3d> initial;
  const Eigen::Isometry3d ref_to_world = rigid(observed[0]->cam_to_world);
  for (const PredictedFrame* f : observed) {
    gray.push_back(lfg::gray_image(*f, p.width, p.height));
    depth.push_back({f->local_points.data() + 2, p.width, p.height, 3});
    initial.push_back(ref_to_world.inverse() * rigid(f->cam_to_world));
  }
  Intrinsics K = known.valid() ? known : observed[0]->intrinsics;
  if (!K.valid()) K = fit_intrinsics(observed[0]->local_points, p.width, p.height);

  r.solve = solve_window_poses(track_features(gray, static_mask(*observed[0], p.width, p.height, o), o.tracks), depth, K,
                               initial, o.solver);
  const WindowPoses& s = r.solve;
  if (!std::isfinite(s.error_after)) {
    r.reason = "too few tracks (" + std::to_string(s.tracks) + ")";
    return r;
  }
  if (o.mode == RefineMode::Auto && !(s.error_after < o.auto_margin * s.error_before)) {
    r.reason = "model poses kept: refinement does not lower the reprojection error";
    return r;
  }
  r.applied = true;
  r.reason = "refined";
  r.future_travel_scale = head_travel_scale(initial, s.cam_to_ref);
  const Eigen::Isometry3d last_before = rigid(observed.back()->cam_to_world);
  for (size_t k = 1; k < observed.size(); ++k) {
    observed[k]->cam_to_world = (ref_to_world * s.cam_to_ref[k]).matrix().cast<float>();
    scale_local_points(*observed[k], s.depth_scale[k]);
  }
  const Eigen::Isometry3d last_after = rigid(observed.back()->cam_to_world);
  for (PredictedFrame* f : future) {  // the model's predicted motion from the last observed camera, in the refined units
    Eigen::Isometry3d motion = last_before.inverse() * rigid(f->cam_to_world);
    motion.translation() *= r.future_travel_scale;
    f->cam_to_world = (last_after * motion).matrix().cast<float>();
    scale_local_points(*f, s.depth_scale.back());
  }
  for (PredictedFrame* f : window) update_world_points(*f);
  return r;
}

}  // namespace

RefineMode parse_refine_mode(const std::string& text) {
  if (text == "auto") return RefineMode::Auto;
  if (text == "on") return RefineMode::On;
  if (text == "off") return RefineMode::Off;
  throw Error("--pose-refine takes auto, on or off, not '" + text + "'");
}

std::string to_string(RefineMode mode) {
  switch (mode) {
    case RefineMode::Auto: return "auto";
    case RefineMode::On: return "on";
    case RefineMode::Off: return "off";
  }
  return "off";
}

namespace {
nlohmann::json tilt_json(const std::vector<Eigen::Vector2d>& tilt) {
  nlohmann::json j = nlohmann::json::array();
  for (const Eigen::Vector2d& t : tilt) j.push_back({t.x(), t.y()});
  return j;
}
}  // namespace

nlohmann::json RefineReport::to_json() const {
  nlohmann::json j{{"mode", mode},
                   {"depth_prior_sigma", depth_prior_sigma},
                   {"depth_tilt_sigma", depth_tilt_sigma},
                   {"heading_sigma_deg", heading_sigma_deg},
                   {"applied", applied},
                   {"seconds", seconds},
                   {"windows", nlohmann::json::array()}};
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  for (const WindowRefinement& w : windows)
    j["windows"].push_back({{"window", w.window},
                            {"applied", w.applied},
                            {"reason", w.reason},
                            {"tracks", w.solve.tracks},
                            {"observations", w.solve.observations},
                            {"inliers", w.solve.inliers},
                            {"error_before_px", number(w.solve.error_before)},
                            {"error_after_px", number(w.solve.error_after)},
                            {"depth_scale", w.solve.depth_scale},
                            {"depth_tilt", tilt_json(w.solve.depth_tilt)},
                            {"future_travel_scale", w.future_travel_scale},
                            {"seconds", w.seconds}});
  return j;
}

RefineReport refine_poses(Prediction& p, const RefineOptions& o) {
  RefineReport report;
  report.mode = to_string(o.mode);
  report.depth_prior_sigma = o.solver.depth_prior_sigma;
  report.depth_tilt_sigma = o.solver.depth_tilt_sigma;
  report.heading_sigma_deg = o.solver.heading_sigma_deg;
  if (o.mode == RefineMode::Off || p.kind == Prediction::Kind::GroundTruth) return report;
  const auto t0 = std::chrono::steady_clock::now();
  const int windows = p.num_windows();
  std::vector<std::vector<PredictedFrame*>> by_window(windows);
  for (PredictedFrame& f : p.frames) by_window[f.window].push_back(&f);
  const ClipCamera camera = clip_camera(p);
  const Intrinsics known = camera.intrinsics;
  if (known.valid())
    spdlog::info("pose refinement uses {}: fx {:.1f} fy {:.1f} (network pixels)",
                 camera.recorded ? "the clip's camera" : "one camera for the clip, the median of the model's estimates", known.fx,
                 known.fy);
  for (int w = 0; w < windows; ++w) {
    const auto tw = std::chrono::steady_clock::now();
    WindowRefinement r = refine_window(p, by_window[w], w, known, o);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tw).count();
    report.applied += r.applied;
    spdlog::debug("pose refinement, window {}: {} (tracks {}, reprojection {:.2f} -> {:.2f} px, inliers {}/{})", w,
                  r.reason, r.solve.tracks, r.solve.error_before, r.solve.error_after, r.solve.inliers,
                  r.solve.observations);
    report.windows.push_back(std::move(r));
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info("pose refinement ({}): {} of {} windows refined in {:.2f} s", report.mode, report.applied, windows,
               report.seconds);
  return report;
}

nlohmann::json refine_poses_once(Prediction& p, const RefineOptions& o) {
  nlohmann::json options = nlohmann::json::parse(p.options.empty() ? "{}" : p.options, nullptr, false);
  if (!options.is_object()) options = nlohmann::json::object();
  if (options.contains("pose_refinement")) return options["pose_refinement"];
  if (p.kind == Prediction::Kind::GroundTruth) return nullptr;
  const nlohmann::json report = refine_poses(p, o).to_json();  // mode off records that it was off
  options["pose_refinement"] = report;
  p.options = options.dump();
  return report;
}

}  // namespace lfg::pose
