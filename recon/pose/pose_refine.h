#pragma once
// Geometric pose refinement of a whole prediction, window by window: the observed cameras of each
// window are re-solved from point tracks and the model's depth (window_pose_solver.h), so a weak or
// off-domain model still yields a usable trajectory. Future frames keep the model's predicted motion,
// expressed relative to the refined last observed camera, its translation put in the refined cameras'
// units (WindowRefinement::future_travel_scale). Window chaining (fusion/window_chain.h) then works on
// the refined poses.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "recon/pose/feature_tracks.h"
#include "recon/pose/window_pose_solver.h"
#include "recon/prediction.h"

namespace lfg::pose {

// auto: keep a window's model poses unless refinement lowers the reprojection error; on: always
// refine; off: never.
enum class RefineMode { Auto, On, Off };
RefineMode parse_refine_mode(const std::string& text);  // "auto" | "on" | "off"; throws lfg::Error otherwise
std::string to_string(RefineMode mode);

struct RefineOptions {
  RefineMode mode = RefineMode::Auto;
  double auto_margin = 0.95;  // auto applies the refinement when error_after < margin * error_before
  bool mask_moving = true;    // no corners on pixels the motion head calls moving (they break the static-scene model)
  TrackOptions tracks;
  SolverOptions solver;
};

struct WindowRefinement {
  int window = 0;
  bool applied = false;
  std::string reason;  // why not applied, or "refined"
  WindowPoses solve;
  // Where applied: what the window's future cameras' motion from its last observed camera was multiplied
  // by, the refined cameras' path over the camera head's (pose_refine.cpp says why); 1 otherwise.
  double future_travel_scale = 1;
  double seconds = 0;
};

struct RefineReport {
  std::string mode;
  double depth_prior_sigma = 0;  // the solver's, as given
  double depth_tilt_sigma = 0;   // the solver's, as given
  double heading_sigma_deg = 0;  // the solver's, as given
  std::vector<WindowRefinement> windows;
  int applied = 0;
  double seconds = 0;
  nlohmann::json to_json() const;  // mode, applied, seconds, windows[] (see docs/fusion-and-outputs.md)
};

// Refines `prediction` in place (cam_to_world of every frame, local points scaled by the solved
// per-frame depth scale, world points recomputed). Ground truth and mode off are left as they are.
// Frames need their images (every prediction from lfg4d has them); a window without is skipped.
RefineReport refine_poses(Prediction& prediction, const RefineOptions& options);

// refine_poses once per prediction: skipped when `prediction.options` (JSON) already records a
// refinement, otherwise run and recorded there under "pose_refinement" (the report's JSON), so a
// prediction refined (or, with mode off, left alone) by `lfg4d predict` is not refined again by
// `fuse`. Returns the recorded report (null for ground truth, which is never refined).
nlohmann::json refine_poses_once(Prediction& prediction, const RefineOptions& options);

}  // namespace lfg::pose
