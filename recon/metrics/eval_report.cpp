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
  columns.{all,observed,future,static_baseline_future}   scored sets: all predicted frames, observed
                                    frames only, future frames only, and the static baseline on future
                                    frames; each holds:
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

using nlohmann::json;

json number_or_null(bool valid, double v) { return valid && std::isfinite(v) ? json(v) : json(nullptr); }

json segmentation_json(const SegmentationScores& s) {
  json iou = json::object();
  for (int k = 0; k < kNumClasses; ++k) iou[kClassNames[k]] = number_or_null(s.valid, s.iou[k]);
  return {{"pa", number_or_null(s.valid, s.pa)},       {"miou", number_or_null(s.valid, s.miou)},
          {"mdice", number_or_null(s.valid, s.mdice)}, {"fwiou", number_or_null(s.valid, s.fwiou)},
          {"pixels", s.pixels},                        {"iou", iou},
          {"excluded_classes", s.excluded_classes}};
}

std::string cell(const json& column, const std::string& pointer, int decimals) {
  const json::json_pointer at(pointer);
  if (!column.contains(at) || !column.at(at).is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, column.at(at).get<double>());
  return buf;
}

namespace {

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
  j["segmentation"] = segmentation_json(c.segmentation);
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

bool is_count(const std::string& key) {
  return key == "frames" || key == "pixels" || key == "pairs" || key == "windows" || key == "future_frames";
}

// Means (sums for counts) of the numbers at one place in several reports; see mean_report_json.
json mean_of(const std::vector<const json*>& values, const std::string& key) {
  const json& first = *values.front();
  if (first.is_object()) {
    json out = json::object();
    for (const auto& [k, v] : first.items()) {
      std::vector<const json*> children;
      for (const json* r : values)
        if (r->is_object() && r->contains(k)) children.push_back(&(*r)[k]);
      out[k] = mean_of(children, k);
    }
    return out;
  }
  bool any_number = false;
  for (const json* v : values) any_number |= v->is_number();
  if (!any_number) return first;
  double sum = 0;
  int n = 0;
  for (const json* v : values)
    if (v->is_number()) {
      sum += v->get<double>();
      ++n;
    }
  return is_count(key) ? json(sum) : json(sum / n);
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
  j["columns"] = {{"all", column_json(r.all)}, {"observed", column_json(r.observed)}, {"future", column_json(r.future)},
                  {"static_baseline_future", column_json(r.baseline)}};
  return j;
}

std::string report_table(const json& r) {
  std::ostringstream out;
  const json& columns = r.at("columns");
  const char* keys[4] = {"all", "observed", "future", "static_baseline_future"};
  char line[192];
  const char* format = "%-32s %10s %10s %10s %16s\n";
  std::snprintf(line, sizeof line, format, "metric", "all", "observed", "future", "static baseline");
  out << line;
  std::snprintf(line, sizeof line, format, "", "", "", "", "(future)");
  out << line;
  auto row = [&](const std::string& name, const std::string& pointer, int decimals) {
    std::string v[4];
    for (int i = 0; i < 4; ++i) v[i] = columns.contains(keys[i]) ? cell(columns[keys[i]], pointer, decimals) : "-";
    std::snprintf(line, sizeof line, format, name.c_str(), v[0].c_str(), v[1].c_str(), v[2].c_str(), v[3].c_str());
    out << line;
  };
  row("frames", "/frames", 0);
  const char* names[kNumDepthAlignments] = {"no alignment", "median scale", "scale+shift"};
  for (int a : {1, 2, 0}) {
    const std::string key = std::string("/depth/") + depth_alignment_name(static_cast<DepthAlignment>(a));
    row(std::string("depth AbsRel (") + names[a] + ")", key + "/abs_rel", 3);
    row(std::string("depth RMSE (") + names[a] + ")", key + "/rmse", 3);
    row(std::string("depth d<1.25 (") + names[a] + ")", key + "/delta1", 3);
  }
  row("ATE (Sim3 Umeyama)", "/trajectory/ate", 3);
  row("RPE rotation deg (mean)", "/trajectory/rpe_rot_deg", 3);
  row("RPE translation (mean)", "/trajectory/rpe_trans", 3);
  row("segmentation PA", "/segmentation/pa", 3);
  row("segmentation mIoU", "/segmentation/miou", 3);
  row("segmentation mDice", "/segmentation/mdice", 3);
  row("segmentation FW-IoU", "/segmentation/fwiou", 3);
  for (int k = 0; k < kNumClasses; ++k)
    row(std::string("  IoU ") + kClassNames[k], std::string("/segmentation/iou/") + kClassNames[k], 3);
  row("motion IoU (pooled, p>0.5)", "/motion/iou", 3);
  row("motion IoU (per-frame mean)", "/motion/mean_frame_iou", 3);
  for (const char* key : keys) {
    if (!columns.contains(key)) continue;
    const json& excluded = columns[key]["segmentation"]["excluded_classes"];
    if (!excluded.is_array() || excluded.empty()) continue;
    out << "segmentation (" << key << "): left out of the means, absent from both masks:";
    for (const auto& name : excluded) out << " " << name.get<std::string>() << ";";
    out << "\n";
  }
  out << "\nstatic baseline: the ground truth of each window's last observed frame copied to its future frames\n";
  for (const auto& n : r.at("notes")) out << "note: " << n.get<std::string>() << "\n";
  return out.str();
}

std::string report_table(const EvalReport& r) {
  std::ostringstream out;
  out << "lfg4d eval: " << r.prediction_file << " against " << r.ground_truth_file << "\n"
      << r.windows << " window(s), " << r.frames << " frame(s) scored, " << r.future_frames << " future\n"
      << "alignment: one fit per window over all its frames (observed + future); depth on non-sky pixels, pooled\n\n";
  return out.str() + report_table(report_json(r));
}

json mean_report_json(const std::vector<json>& reports) {
  if (reports.empty()) return json::object();
  std::vector<const json*> all;
  for (const json& r : reports) all.push_back(&r);
  json mean = mean_of(all, "");
  json notes = json::array();
  for (const json& r : reports)
    for (const auto& n : r.value("notes", json::array())) notes.push_back(n);
  mean["notes"] = notes;
  mean["reports"] = reports.size();
  return mean;
}

}  // namespace lfg::metrics
