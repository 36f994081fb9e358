#pragma once
// Scoring a prediction against ground truth (`lfg4d eval`): depth, camera trajectory, semantic
// segmentation and motion masks, on all predicted frames, observed frames only and future frames only, next to the
// paper's static baseline (the last observed frame's ground truth copied to each future frame).
//
// Conventions (also printed with the results):
//  - frames are matched to the ground truth by frame_index; a prediction may hold several windows
//    and a frame may appear in several of them: every occurrence is scored;
//  - alignment (depth scale/shift, trajectory Sim(3)) is fitted once per window over all of the
//    window's frames (observed and future), because each window is one inference with its own scale;
//    the "observed" and "future" columns then score those frames of each window with that fit;
//  - depth: z of local_points; valid pixels have ground-truth confidence > 0 (not sky) and depth > 0;
//    no depth cap; metrics pooled over the valid pixels of all scored frames;
//  - trajectory: camera centres of camera_poses; ATE is the RMSE over scored frames after the Sim(3)
//    Umeyama fit; RPE over consecutive frames of a window (a pair is scored in the future column
//    when its second frame is a future frame), mean rotation in degrees and mean translation;
//  - segmentation: argmax of the 7 class probabilities, one confusion matrix per column;
//  - motion: probability > 0.5; IoU pooled over pixels, and the mean of per-frame IoU.
//
// JSON keys (`lfg4d eval --json`), also printed by `lfg4d eval --help`: see kEvalJsonKeys.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "recon/metrics/depth_metrics.h"
#include "recon/metrics/motion_metrics.h"
#include "recon/metrics/segmentation_metrics.h"
#include "recon/metrics/trajectory_metrics.h"
#include "recon/prediction.h"

namespace lfg::metrics {

inline constexpr int kNumDepthAlignments = 3;  // indexed by DepthAlignment

struct ColumnScores {
  int frames = 0;
  DepthScores depth[kNumDepthAlignments];
  TrajectoryScores trajectory;
  SegmentationScores segmentation;
  MotionScores motion;
};

// The frames a column scores.
enum class Column { All, Observed, Future };

struct EvalReport {
  std::string prediction_file, ground_truth_file;
  int windows = 0, frames = 0, future_frames = 0;
  ColumnScores all, observed, future;  // the prediction
  ColumnScores baseline;     // static baseline, future frames only
  std::vector<std::string> notes;  // skipped metrics and why
};

// Throws lfg::Error naming the file and array when sizes differ or a predicted frame has no
// ground truth. The file names are only used in messages and in the report.
EvalReport evaluate(const Prediction& prediction, const Prediction& ground_truth, const std::string& prediction_file,
                    const std::string& ground_truth_file);

nlohmann::json report_json(const EvalReport& report);
// The table of a report_json (one evaluation, or mean_report_json over several).
std::string report_table(const nlohmann::json& report);
std::string report_table(const EvalReport& report);

// The mean over evaluations (report_json of each, e.g. held-out clips): every number that is not
// null in at least one of them becomes its mean over those that have it; counts (frames, pixels,
// pairs, windows) become sums; "notes" are joined, other values come from the first report.
nlohmann::json mean_report_json(const std::vector<nlohmann::json>& reports);

// Documentation of every JSON key, for `lfg4d eval --help` and docs/evaluation.md.
extern const char* const kEvalJsonKeys;

// Shared by the report writers: a number, or null when not valid or not finite; and a number of a
// JSON object as table text ("-" when null or absent), found by a '/'-separated JSON pointer.
nlohmann::json number_or_null(bool valid, double v);
// A SegmentationScores as the "segmentation" object of report_json.
nlohmann::json segmentation_json(const SegmentationScores& scores);
std::string cell(const nlohmann::json& object, const std::string& pointer, int decimals = 3);

}  // namespace lfg::metrics
