#include "recon/metrics/trajectory_io.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>

#include "recon/error.h"
#include "recon/prediction_io.h"

namespace lfg::metrics {
namespace {

namespace fs = std::filesystem;

// Rotations in text files carry 6 to 7 significant digits; anything further off is not a rotation.
constexpr double kRotationTolerance = 1e-3;

std::ifstream open_text(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw file_error(path.string(), "cannot be opened");
  return in;
}

bool is_blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }
bool is_comment(const std::string& line) {
  const size_t first = line.find_first_not_of(" \t\r");
  return first != std::string::npos && line[first] == '#';
}

std::string line_name(const fs::path& path, int line) { return path.string() + ": line " + std::to_string(line); }

// The whitespace-separated numbers of one line; a field that is not a finite number is an error.
std::vector<double> parse_numbers(const std::string& line, const fs::path& path, int line_number) {
  std::vector<double> out;
  const char* p = line.c_str();
  while (true) {
    while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
    if (*p == '\0') return out;
    const char* end = p;
    while (*end && *end != ' ' && *end != '\t' && *end != '\r') ++end;
    const std::string field(p, end);
    char* stop = nullptr;
    errno = 0;
    const double v = std::strtod(field.c_str(), &stop);
    if (stop != field.c_str() + field.size() || errno == ERANGE || !std::isfinite(v))
      throw Error(line_name(path, line_number) + ": '" + field + "' is not a finite number");
    out.push_back(v);
    p = end;
  }
}

void check_rotation(const Eigen::Matrix3d& r, const fs::path& path, int line_number) {
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off <= kRotationTolerance) || !(r.determinant() > 0))
    throw Error(line_name(path, line_number) + ": the 3x3 block is not a rotation (|R^T R - I| = " + std::to_string(off) +
                ", det = " + std::to_string(r.determinant()) + ")");
}

bool is_zip(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path.string(), "cannot be opened");
  char magic[4] = {};
  in.read(magic, 4);
  return in.gcount() == 4 && magic[0] == 'P' && magic[1] == 'K' && magic[2] == 3 && magic[3] == 4;
}

// Field count of the first line that is neither blank nor a comment (0 for a file without one).
size_t first_data_fields(const fs::path& path) {
  std::ifstream in = open_text(path);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (is_blank(line) || is_comment(line)) continue;
    return parse_numbers(line, path, number).size();
  }
  return 0;
}

GroundTruth from_npz(const fs::path& path) {
  GroundTruth truth;
  truth.format = TruthFormat::GroundTruthNpz;
  Prediction p = load_prediction(path);
  if (p.kind != Prediction::Kind::GroundTruth)
    throw file_error(path.string(), "is a prediction (kind = \"prediction\"), not ground truth");
  std::map<int, const PredictedFrame*> first;
  for (const PredictedFrame& f : p.frames) first.emplace(f.frame_index, &f);
  if (first.empty()) throw file_error(path.string(), "holds no frames");
  for (const auto& [index, f] : first) {
    truth.frame_index.push_back(index);
    truth.poses.push_back({f->time, f->cam_to_world.cast<double>()});
  }
  truth.prediction = std::move(p);
  return truth;
}

}  // namespace

std::vector<Eigen::Matrix4d> read_kitti_poses(const fs::path& path) {
  std::ifstream in = open_text(path);
  std::vector<Eigen::Matrix4d> poses;
  int number = 0, blank_at = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (is_blank(line)) {
      if (!blank_at) blank_at = number;
      continue;
    }
    if (blank_at)  // line k is frame k: a gap would shift every later frame
      throw Error(line_name(path, blank_at) + ": empty line before more poses (line k of a KITTI poses file is frame k)");
    const std::vector<double> v = parse_numbers(line, path, number);
    if (v.size() != 12)
      throw Error(line_name(path, number) + ": " + std::to_string(v.size()) +
                  " numbers, a KITTI pose has 12 (row-major 3x4 camera-to-world)");
    Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) pose(r, c) = v[4 * r + c];
    check_rotation(pose.topLeftCorner<3, 3>(), path, number);
    poses.push_back(pose);
  }
  if (poses.empty()) throw file_error(path.string(), "holds no poses");
  return poses;
}

std::vector<TimedPose> read_tum_trajectory(const fs::path& path) {
  std::ifstream in = open_text(path);
  std::vector<TimedPose> poses;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (is_blank(line) || is_comment(line)) continue;
    const std::vector<double> v = parse_numbers(line, path, number);
    if (v.size() != 8)
      throw Error(line_name(path, number) + ": " + std::to_string(v.size()) +
                  " numbers, a TUM pose has 8 (timestamp tx ty tz qx qy qz qw)");
    Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (!(std::abs(q.norm() - 1) <= kRotationTolerance))
      throw Error(line_name(path, number) + ": the quaternion has norm " + std::to_string(q.norm()) + ", not 1");
    if (!poses.empty() && !(v[0] > poses.back().time))
      throw Error(line_name(path, number) + ": timestamp " + std::to_string(v[0]) + " does not increase");
    TimedPose p;
    p.time = v[0];
    p.cam_to_world.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
    p.cam_to_world.topRightCorner<3, 1>() = Eigen::Vector3d(v[1], v[2], v[3]);
    poses.push_back(p);
  }
  if (poses.empty()) throw file_error(path.string(), "holds no poses");
  return poses;
}

const char* truth_format_name(TruthFormat format) {
  switch (format) {
    case TruthFormat::GroundTruthNpz: return "gt.npz";
    case TruthFormat::Kitti: return "kitti";
    case TruthFormat::Tum: return "tum";
  }
  return "";
}

GroundTruth load_ground_truth(const fs::path& path) {
  if (!fs::is_regular_file(path)) throw file_error(path.string(), "is not a file");
  GroundTruth truth;
  if (is_zip(path)) {
    truth = from_npz(path);
  } else {
    const size_t fields = first_data_fields(path);
    if (fields == 12) {
      truth.format = TruthFormat::Kitti;
      const std::vector<Eigen::Matrix4d> poses = read_kitti_poses(path);
      for (size_t k = 0; k < poses.size(); ++k) {
        truth.frame_index.push_back(static_cast<int>(k));
        truth.poses.push_back({0.0, poses[k]});
      }
    } else if (fields == 8) {
      truth.format = TruthFormat::Tum;
      truth.poses = read_tum_trajectory(path);
    } else {
      throw file_error(path.string(), fields == 0 ? "holds no poses"
                                                  : "is neither a gt.npz, a KITTI poses file (12 numbers per line) nor a "
                                                    "TUM trajectory (8 per line): its first data line has " +
                                                        std::to_string(fields) + " numbers");
    }
  }
  truth.file = path.string();
  return truth;
}

std::vector<Eigen::Matrix4d> match_ground_truth(const GroundTruth& truth, const std::vector<TrajectoryFrame>& frames) {
  std::vector<Eigen::Matrix4d> out;
  if (truth.format != TruthFormat::Tum) {
    std::map<int, size_t> by_index;
    for (size_t k = 0; k < truth.frame_index.size(); ++k) by_index.emplace(truth.frame_index[k], k);
    for (const TrajectoryFrame& f : frames) {
      const auto it = by_index.find(f.frame_index);
      if (it == by_index.end())
        throw file_error(truth.file, "no pose for frame_index " + std::to_string(f.frame_index) + " (it holds frames " +
                                         std::to_string(by_index.begin()->first) + ".." +
                                         std::to_string(by_index.rbegin()->first) + ")");
      out.push_back(truth.poses[it->second].cam_to_world);
    }
    return out;
  }
  std::vector<double> steps;
  for (size_t k = 1; k < frames.size(); ++k) steps.push_back(frames[k].time - frames[k - 1].time);
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  const double step = steps.empty() ? 0 : steps[steps.size() / 2];
  if (!(step > 0))
    throw file_error(truth.file, "a TUM trajectory is matched by time, but the scored frames have no distinct times");
  for (const TrajectoryFrame& f : frames) {
    const auto after = std::lower_bound(truth.poses.begin(), truth.poses.end(), f.time,
                                        [](const TimedPose& p, double t) { return p.time < t; });
    const TimedPose* best = nullptr;
    if (after != truth.poses.end()) best = &*after;
    if (after != truth.poses.begin() && (!best || f.time - std::prev(after)->time < best->time - f.time))
      best = &*std::prev(after);
    if (!(std::abs(best->time - f.time) < 0.5 * step))
      throw file_error(truth.file, "no pose within half a frame step (" + std::to_string(0.5 * step) + " s) of frame " +
                                       std::to_string(f.frame_index) + " at " + std::to_string(f.time) +
                                       " s (timestamps are matched as seconds since the clip's start)");
    out.push_back(best->cam_to_world);
  }
  return out;
}

}  // namespace lfg::metrics
