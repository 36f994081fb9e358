#include "recon/metrics/evaluate.h"

#include <cmath>
#include <map>

#include "recon/error.h"

namespace lfg::metrics {
namespace {

// One predicted frame paired with its ground truth. For the static baseline, `pred` points at the
// ground truth of the window's last observed frame.
struct ScoredFrame {
  const PredictedFrame* pred;
  const PredictedFrame* gt;
  bool future;
};
using Window = std::vector<ScoredFrame>;

bool in_column(const ScoredFrame& f, Column column) {
  return column == Column::All || (column == Column::Future) == f.future;
}

bool valid_depth_pixel(const PredictedFrame& gt, const PredictedFrame& pred, size_t px) {
  const float g = gt.depth(px), p = pred.depth(px);
  return gt.confidence[px] > 0 && g > 0 && std::isfinite(g) && std::isfinite(p);
}

void score_depth(const std::vector<Window>& windows, Column column, ColumnScores& out) {
  DepthAccumulator acc[kNumDepthAlignments];
  for (const Window& w : windows) {
    std::vector<float> pred, gt, pred_positive, gt_positive;  // fit samples over the whole window
    for (const ScoredFrame& f : w)
      for (size_t px = 0; px < f.gt->confidence.size(); ++px) {
        if (!valid_depth_pixel(*f.gt, *f.pred, px)) continue;
        pred.push_back(f.pred->depth(px));
        gt.push_back(f.gt->depth(px));
        if (pred.back() > 0) {
          pred_positive.push_back(pred.back());
          gt_positive.push_back(gt.back());
        }
      }
    for (int a = 0; a < kNumDepthAlignments; ++a) {
      const auto alignment = static_cast<DepthAlignment>(a);
      const DepthFit fit = alignment == DepthAlignment::MedianScale ? fit_depth_alignment(alignment, pred_positive, gt_positive)
                                                                    : fit_depth_alignment(alignment, pred, gt);
      if (!fit.valid) continue;
      for (const ScoredFrame& f : w) {
        if (!in_column(f, column)) continue;
        for (size_t px = 0; px < f.gt->confidence.size(); ++px)
          if (valid_depth_pixel(*f.gt, *f.pred, px)) acc[a].add(f.pred->depth(px), f.gt->depth(px), fit);
      }
    }
  }
  for (int a = 0; a < kNumDepthAlignments; ++a) out.depth[a] = acc[a].scores();
}

Eigen::Vector3d centre(const PredictedFrame& f) { return f.cam_to_world.topRightCorner<3, 1>().cast<double>(); }

void score_trajectory(const std::vector<Window>& windows, Column column, ColumnScores& out) {
  TrajectoryAccumulator acc;
  for (const Window& w : windows) {
    std::vector<Eigen::Vector3d> pred, gt;
    for (const ScoredFrame& f : w) {
      pred.push_back(centre(*f.pred));
      gt.push_back(centre(*f.gt));
    }
    const Sim3 sim = umeyama_sim3(pred, gt);
    for (size_t i = 0; i < w.size(); ++i) {
      if (!in_column(w[i], column)) continue;
      acc.add_residual(gt[i], sim.apply(pred[i]));
      if (i == 0) continue;
      acc.add_pair(relative_pose_error(w[i - 1].gt->cam_to_world.cast<double>(), w[i].gt->cam_to_world.cast<double>(),
                                       sim.apply(Eigen::Matrix4d(w[i - 1].pred->cam_to_world.cast<double>())),
                                       sim.apply(Eigen::Matrix4d(w[i].pred->cam_to_world.cast<double>()))));
    }
  }
  out.trajectory = acc.scores();
}

void score_segmentation(const std::vector<Window>& windows, Column column, ColumnScores& out) {
  ConfusionMatrix confusion;
  for (const Window& w : windows)
    for (const ScoredFrame& f : w) {
      if (!in_column(f, column)) continue;
      for (size_t px = 0; px < f.gt->confidence.size(); ++px) confusion.add(f.gt->label(px), f.pred->label(px));
    }
  out.segmentation = confusion.scores();
}

void score_motion(const std::vector<Window>& windows, Column column, ColumnScores& out) {
  MotionAccumulator acc;
  for (const Window& w : windows)
    for (const ScoredFrame& f : w)
      if (in_column(f, column))
        acc.add_frame(f.pred->motion.data(), f.gt->motion.data(), static_cast<int64_t>(f.gt->motion.size()));
  out.motion = acc.scores();
}

struct Available {
  bool semantics, motion;
};

ColumnScores score_column(const std::vector<Window>& windows, Column column, Available have) {
  ColumnScores c;
  for (const Window& w : windows)
    for (const ScoredFrame& f : w) c.frames += in_column(f, column);
  if (c.frames == 0) return c;
  score_depth(windows, column, c);
  score_trajectory(windows, column, c);
  if (have.semantics) score_segmentation(windows, column, c);
  if (have.motion) score_motion(windows, column, c);
  return c;
}

std::string size_text(const Prediction& p) { return std::to_string(p.width) + "x" + std::to_string(p.height); }

}  // namespace

EvalReport evaluate(const Prediction& prediction, const Prediction& ground_truth, const std::string& prediction_file,
                    const std::string& ground_truth_file) {
  EvalReport report;
  report.prediction_file = prediction_file;
  report.ground_truth_file = ground_truth_file;
  if (prediction.frames.empty()) throw file_error(prediction_file, "holds no frames");
  if (prediction.width != ground_truth.width || prediction.height != ground_truth.height)
    throw file_error(prediction_file, "local_points are " + size_text(prediction) + " per frame but the ground truth " +
                                          ground_truth_file + " is " + size_text(ground_truth) +
                                          " (predict at the ground truth's size)");

  std::map<int, const PredictedFrame*> gt_by_index;
  for (const PredictedFrame& f : ground_truth.frames) gt_by_index.emplace(f.frame_index, &f);
  const Available gt_has{ground_truth.frames[0].has_semantics(), ground_truth.frames[0].has_motion()};
  const Available pred_has{prediction.frames[0].has_semantics(), prediction.frames[0].has_motion()};

  std::map<int, Window> windows, baseline_windows;
  int future_past_the_end = 0;  // the last windows predict frames the clip never reaches: nothing to score
  for (const PredictedFrame& f : prediction.frames) {
    const auto it = gt_by_index.find(f.frame_index);
    if (it == gt_by_index.end() && f.is_future && f.frame_index > gt_by_index.rbegin()->first) {
      ++future_past_the_end;
      continue;
    }
    if (it == gt_by_index.end())
      throw file_error(prediction_file, "frame_index " + std::to_string(f.frame_index) + " (window " + std::to_string(f.window) +
                                            ") has no frame in the ground truth " + ground_truth_file);
    if (f.has_semantics() != pred_has.semantics || f.has_motion() != pred_has.motion)
      throw file_error(prediction_file, "frames differ in which arrays they hold");
    windows[f.window].push_back({&f, it->second, f.is_future});
    report.frames += 1;
    report.future_frames += f.is_future;
  }
  report.windows = static_cast<int>(windows.size());

  // Static baseline: each future frame gets the ground truth of its window's last observed frame.
  int windows_without_observed = 0;
  for (const auto& [index, w] : windows) {
    const PredictedFrame* last_observed = nullptr;
    for (const ScoredFrame& f : w)
      if (!f.future) last_observed = f.gt;
    if (!last_observed) {
      windows_without_observed += w.empty() ? 0 : 1;
      continue;
    }
    Window& b = baseline_windows[index];
    for (const ScoredFrame& f : w) b.push_back({f.future ? last_observed : f.gt, f.gt, f.future});
  }
  std::vector<Window> pred_list, baseline_list;
  for (auto& [index, w] : windows) pred_list.push_back(std::move(w));
  for (auto& [index, w] : baseline_windows) baseline_list.push_back(std::move(w));

  const Available scored{pred_has.semantics && gt_has.semantics, pred_has.motion && gt_has.motion};
  if (!gt_has.semantics) report.notes.push_back("segmentation skipped: the ground truth has no 'segmentation' array");
  else if (!pred_has.semantics) report.notes.push_back("segmentation skipped for the prediction: it has no 'semantics' array");
  if (!gt_has.motion) report.notes.push_back("motion skipped: the ground truth has no 'motion' array");
  else if (!pred_has.motion) report.notes.push_back("motion skipped for the prediction: it has no 'motion' array");
  if (future_past_the_end > 0)
    report.notes.push_back(std::to_string(future_past_the_end) +
                           " future frame(s) predict past the ground truth's last frame and are not scored");
  if (report.future_frames == 0) report.notes.push_back("no future frames: the future column and the static baseline are empty");
  if (windows_without_observed > 0)
    report.notes.push_back(std::to_string(windows_without_observed) + " window(s) without observed frames have no static baseline");

  report.all = score_column(pred_list, Column::All, scored);
  report.observed = score_column(pred_list, Column::Observed, scored);
  report.future = score_column(pred_list, Column::Future, scored);
  report.baseline = score_column(baseline_list, Column::Future, gt_has);
  return report;
}

}  // namespace lfg::metrics
