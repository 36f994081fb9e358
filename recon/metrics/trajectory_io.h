#pragma once
// Ground-truth camera trajectories for whole-clip scoring (`lfg4d eval --scene` / `--whole-clip`), from
// three kinds of file, told apart by their content:
//  - a gt.npz (the prediction format with kind = "ground_truth", `lfg4d synth`): poses by frame_index;
//  - a KITTI odometry poses.txt: 12 numbers per line, the row-major 3x4 camera-to-world pose; line k
//    (counting from 0) is frame index k;
//  - a TUM RGB-D trajectory: `timestamp tx ty tz qx qy qz qw` per line (camera-to-world, quaternion
//    w last, '#' comments), matched by time.
// Every malformed file is a one-line lfg::Error naming the file and the line.
#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "recon/prediction.h"

namespace lfg::metrics {

// Line k of a KITTI poses.txt is entry k.
std::vector<Eigen::Matrix4d> read_kitti_poses(const std::filesystem::path& path);

struct TimedPose {
  double time = 0;  // seconds
  Eigen::Matrix4d cam_to_world = Eigen::Matrix4d::Identity();
};
// Strictly increasing timestamps.
std::vector<TimedPose> read_tum_trajectory(const std::filesystem::path& path);

enum class TruthFormat { GroundTruthNpz, Kitti, Tum };
const char* truth_format_name(TruthFormat format);  // "gt.npz", "kitti", "tum"

struct GroundTruth {
  std::string file;
  TruthFormat format = TruthFormat::Kitti;
  std::vector<TimedPose> poses;          // TUM: by time. gt.npz and KITTI: entry per pose, see frame_index
  std::vector<int> frame_index;          // gt.npz and KITTI: the frame of each pose (KITTI: 0, 1, ...)
  std::optional<Prediction> prediction;  // gt.npz: the whole ground truth (depth and points for the cloud)
};

// Detects the format (a ZIP archive is a gt.npz; a text file is KITTI or TUM by the number of fields
// of its first data line) and reads it.
GroundTruth load_ground_truth(const std::filesystem::path& path);

// One observed camera of the trajectory being scored.
struct TrajectoryFrame {
  int frame_index = 0;
  double time = 0;
  Eigen::Matrix4d cam_to_world = Eigen::Matrix4d::Identity();
};

// The true camera-to-world pose of each frame, in order: gt.npz and KITTI by frame_index, TUM by the
// nearest timestamp within half the frames' median time step. A frame without truth is an error
// naming the ground-truth file and the frame.
std::vector<Eigen::Matrix4d> match_ground_truth(const GroundTruth& truth, const std::vector<TrajectoryFrame>& frames);

}  // namespace lfg::metrics
