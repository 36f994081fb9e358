#pragma once
// How far LFG's predicted future poses of moving objects were from what it later saw: for each pose an
// instance has in a predicted frame, the observed pose of the same instance in the same frame (when it
// was tracked there) gives a translation error (object origin, world units) and a rotation error. Grouped
// per instance and per horizon (frames between the window's last observed frame and the predicted one),
// for fusion_report.json.
#include <vector>

#include "recon/scene.h"

namespace lfg::fusion {

struct PredictionErrorStats {
  int pairs = 0;               // predicted poses with an observed pose at the same frame
  double mean_translation = 0; // world units (metres for synthetic ground truth)
  double max_translation = 0;
  double mean_rotation_deg = 0;
};

struct InstancePredictionError {
  int instance_id = 0;
  PredictionErrorStats stats;
};

struct HorizonPredictionError {
  int horizon = 0;  // frame_index - predicted_from
  PredictionErrorStats stats;
};

struct PredictionErrorReport {
  std::vector<InstancePredictionError> instances;  // instances with at least one pair, by id
  std::vector<HorizonPredictionError> horizons;    // increasing horizon
  PredictionErrorStats all;
};

PredictionErrorReport instance_prediction_errors(const Scene4D& scene);

}  // namespace lfg::fusion
