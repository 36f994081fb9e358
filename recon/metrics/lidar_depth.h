#pragma once
// A prediction's observed-frame depth against LiDAR depth maps of its source frames (`lfg4d eval --pred
// P.npz --lidar DIR`): KITTI's depth-benchmark PNGs (16-bit, metres x 256, 0 = no return), one per
// source frame, named so that sorting by name gives the frame order (kitti-raw-lidar's depth_lidar/).
// Each LiDAR pixel is carried through the prediction's network view into its maps; the standard
// monocular scores (AbsRel, RMSE, delta < 1.25) follow one median scale for the whole clip, which is
// what fusion needs, and, for comparison with the literature, one per frame. Measuring only: never a
// training signal.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "recon/metrics/depth_metrics.h"
#include "recon/prediction.h"

namespace lfg::metrics {

struct LidarDepthOptions {
  double min_depth = kMinDepth, max_depth = 80;  // metres, of the LiDAR; farther returns are left out
};

struct LidarDepthReport {
  int frames = 0;           // observed frames scored (each source frame once, from its earliest window)
  double clip_scale = 0;    // median(LiDAR) / median(prediction) over every scored pixel
  DepthScores clip;         // after clip_scale
  DepthScores per_frame;    // after each frame's own median scale
};

// Throws lfg::Error naming DIR when it holds no depth PNG, a PNG that is not 16-bit single-channel, or
// fewer PNGs than the prediction's highest source frame needs, and naming the prediction when its maps
// have no depth to score.
LidarDepthReport evaluate_lidar_depth(const Prediction& prediction, const std::filesystem::path& dir,
                                      const LidarDepthOptions& options = {});

nlohmann::json lidar_report_json(const LidarDepthReport& report);
std::string lidar_report_table(const LidarDepthReport& report, const std::string& prediction, const std::string& dir);

}  // namespace lfg::metrics
