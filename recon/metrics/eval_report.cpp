// Presenting an EvalReport: JSON with documented keys, and a terminal table.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "recon/metrics/evaluate.h"

namespace lfg::metrics {

const char* const kEvalJsonKeys = R"(JSON keys (lfg4d eval --json); a metric that could not be computed is null:
  prediction, ground_truth          the two files
  windows, frames, future_frames    counts in the prediction (a frame in two windows counts twice)
  conventions.{depth,trajectory,segmentation,motion,baseline,matching}   how each metric was computed
  notes[]                           metrics skipped and why
  columns.{all,future,static_baseline_future}   scored sets: all predicted frames, future frames only,
                                    and the static baseline on future frames; each holds:
    frames                          frames scored
    depth.{none,median_scale,scale_shift}.{abs_rel,rmse,delta1,pixels}
                                    AbsRel, RMSE (ground-truth units, metres for synth), fraction with
                                    max(d/d*, d*/d) < 1.25, valid pixels; by alignment
    trajectory.{ate,rpe_rot_deg,rpe_trans,frames,pairs}
                                    ATE (RMSE after Sim(3) Umeyama), mean RPE rotation (degrees) and
                                    translation over consecutive pairs
    segmentation.{pa,miou,mdice,fwiou,pixels,iou.<class>,excluded_classes[]}
                                    from one confusion matrix; classes with an empty union excluded
    motion.{iou,mean_frame_iou,pixels,frames}   threshold 0.5; pooled IoU and mean per-frame IoU)";

namespace {

using nlohmann::json;

json number_or_null(bool valid, double v) { return valid && std::isfinite(v) ? json(v) : json(nullptr); }

json column_json(const ColumnScores& c) {
  json j;
  j["frames"] = c.frames;
  json depth = json::object();
  for (int a = 0; a < kNumDepthAlignments; ++a) {
    const DepthScores& d = c.depth[a];
    depth[depth_alignment_name(static_cast<DepthAlignment>(a))] = {
        {"abs_rel", number_or_null(d.valid, d.abs_rel)}, {"rmse", number_or_null(d.valid, d.rmse)},
        {"delta1", number_or_null(d.valid, d.delta1)}, {"pixels", d.pixels}};
  }
  j["depth"] = depth;
  const TrajectoryScores& t = c.trajectory;
  j["trajectory"] = {{"ate", number_or_null(t.valid, t.ate)}, {"rpe_rot_deg", number_or_null(t.pairs > 0, t.rpe_rot_deg)},
                     {"rpe_trans", number_or_null(t.pairs > 0, t.rpe_trans)}, {"frames", t.frames}, {"pairs", t.pairs}};
  const SegmentationScores& s = c.segmentation;
  json iou = json::object();
  for (int k = 0; k < kNumClasses; ++k) iou[kClassNames[k]] = number_or_null(s.valid, s.iou[k]);
  j["segmentation"] = {{"pa", number_or_null(s.valid, s.pa)},       {"miou", number_or_null(s.valid, s.miou)},
                       {"mdice", number_or_null(s.valid, s.mdice)}, {"fwiou", number_or_null(s.valid, s.fwiou)},
                       {"pixels", s.pixels},                        {"iou", iou},
                       {"excluded_classes", s.excluded_classes}};
  const MotionScores& m = c.motion;
  j["motion"] = {{"iou", number_or_null(m.valid, m.iou)}, {"mean_frame_iou", number_or_null(m.valid, m.mean_frame_iou)},
                 {"pixels", m.pixels}, {"frames", m.frames}};
  return j;
}

json conventions() {
  return {
      {"matching", "predicted frames matched to ground truth by frame_index; every occurrence in every window is scored"},
      {"depth", "z of local_points on pixels with ground-truth conf > 0 and depth > 0, no cap; one alignment per window "
                "fitted over all its frames (median scale = median(d*)/median(d); scale_shift = least squares), depth "
                "clamped to 1e-3 after the shift; pooled over pixels"},
      {"trajectory", "camera centres; one Sim(3) Umeyama fit per window over all its frames; ATE = RMSE of aligned "
                     "centres over scored frames; RPE over consecutive frames of a window (scored when the second frame "
                     "is scored), mean rotation (degrees) and mean translation"},
      {"segmentation", "argmax of the 7 classes (road, vehicle, person, traffic light, traffic sign, sky, background); "
                       "one confusion matrix per column; classes with an empty union excluded from the means"},
      {"motion", "probability > 0.5; IoU pooled over pixels and the mean of per-frame IoU (1 when both masks are empty)"},
      {"baseline", "static baseline: the ground truth of each window's last observed frame (depth, pose, labels, motion) "
                   "copied to its future frames (the paper's baseline); scored on future frames only"}};
}

std::string cell(bool valid, double v, int decimals = 3) {
  if (!valid || !std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

nlohmann::json report_json(const EvalReport& r) {
  json j;
  j["prediction"] = r.prediction_file;
  j["ground_truth"] = r.ground_truth_file;
  j["windows"] = r.windows;
  j["frames"] = r.frames;
  j["future_frames"] = r.future_frames;
  j["conventions"] = conventions();
  j["notes"] = r.notes;
  j["columns"] = {{"all", column_json(r.all)}, {"future", column_json(r.future)},
                  {"static_baseline_future", column_json(r.baseline)}};
  return j;
}

std::string report_table(const EvalReport& r) {
  std::ostringstream out;
  out << "lfg4d eval: " << r.prediction_file << " against " << r.ground_truth_file << "\n"
      << r.windows << " window(s), " << r.frames << " frame(s) scored, " << r.future_frames << " future\n"
      << "alignment: one fit per window over all its frames (observed + future); depth on non-sky pixels, pooled\n\n";
  const ColumnScores* cols[3] = {&r.all, &r.future, &r.baseline};
  char line[160];
  std::snprintf(line, sizeof line, "%-32s %12s %12s %16s\n", "metric", "all", "future", "static baseline");
  out << line;
  std::snprintf(line, sizeof line, "%-32s %12s %12s %16s\n", "", "", "", "(future)");
  out << line;
  auto row = [&](const std::string& name, auto get) {
    std::string v[3];
    for (int i = 0; i < 3; ++i) v[i] = get(*cols[i]);
    std::snprintf(line, sizeof line, "%-32s %12s %12s %16s\n", name.c_str(), v[0].c_str(), v[1].c_str(), v[2].c_str());
    out << line;
  };
  row("frames", [](const ColumnScores& c) { return std::to_string(c.frames); });
  const char* names[kNumDepthAlignments] = {"no alignment", "median scale", "scale+shift"};
  for (int a : {1, 2, 0}) {
    row(std::string("depth AbsRel (") + names[a] + ")", [a](const ColumnScores& c) { return cell(c.depth[a].valid, c.depth[a].abs_rel); });
    row(std::string("depth RMSE (") + names[a] + ")", [a](const ColumnScores& c) { return cell(c.depth[a].valid, c.depth[a].rmse); });
    row(std::string("depth d<1.25 (") + names[a] + ")", [a](const ColumnScores& c) { return cell(c.depth[a].valid, c.depth[a].delta1); });
  }
  row("ATE (Sim3 Umeyama)", [](const ColumnScores& c) { return cell(c.trajectory.valid, c.trajectory.ate); });
  row("RPE rotation deg (mean)", [](const ColumnScores& c) { return cell(c.trajectory.pairs > 0, c.trajectory.rpe_rot_deg); });
  row("RPE translation (mean)", [](const ColumnScores& c) { return cell(c.trajectory.pairs > 0, c.trajectory.rpe_trans); });
  row("segmentation PA", [](const ColumnScores& c) { return cell(c.segmentation.valid, c.segmentation.pa); });
  row("segmentation mIoU", [](const ColumnScores& c) { return cell(c.segmentation.valid, c.segmentation.miou); });
  row("segmentation mDice", [](const ColumnScores& c) { return cell(c.segmentation.valid, c.segmentation.mdice); });
  row("segmentation FW-IoU", [](const ColumnScores& c) { return cell(c.segmentation.valid, c.segmentation.fwiou); });
  row("motion IoU (pooled, p>0.5)", [](const ColumnScores& c) { return cell(c.motion.valid, c.motion.iou); });
  row("motion IoU (per-frame mean)", [](const ColumnScores& c) { return cell(c.motion.valid, c.motion.mean_frame_iou); });
  const char* col_names[3] = {"all", "future", "static baseline"};
  for (int i = 0; i < 3; ++i) {
    if (cols[i]->segmentation.excluded_classes.empty()) continue;
    out << "segmentation (" << col_names[i] << "): left out of the means, absent from both masks:";
    for (const auto& name : cols[i]->segmentation.excluded_classes) out << " " << name << ";";
    out << "\n";
  }
  out << "\nstatic baseline: the ground truth of each window's last observed frame copied to its future frames\n";
  for (const auto& n : r.notes) out << "note: " << n << "\n";
  return out.str();
}

}  // namespace lfg::metrics
