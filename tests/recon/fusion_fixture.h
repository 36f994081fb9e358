#pragma once
// A tiny analytic street for fusion tests: a ground plane (y = 0, OpenCV axes, y down), a parked
// box car, a building block and two moving boxes (one driving ahead, one crossing), seen by a
// forward-moving, slowly turning pinhole camera on a curved path (or a straight one: FixtureScene's
// path parameters). Every pixel is ray cast exactly, so the ground
// truth is known: points, class, instance, motion. Helpers cut the clip into windows and move each
// window by a random similarity, as a model's output would be, with optional noise and outliers.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "recon/fusion/sim3.h"
#include "recon/prediction.h"
#include "recon/scene.h"

namespace lfg::test {

struct FixtureBox {
  Eigen::Vector3f center0, half, velocity;  // centre at t = 0, half extents, world velocity (m/s)
  uint8_t label;
  int instance;
  bool moving() const { return velocity.squaredNorm() > 0; }
  Eigen::Vector3f center(double t) const { return center0 + velocity * static_cast<float>(t); }
};

struct FixtureScene {
  int width = 160, height = 96, frames = 12;
  double hz = 10;
  Intrinsics K{120, 120, 79.5f, 47.5f};
  std::vector<FixtureBox> boxes;
  // The camera's path: x = drift t^2, z = speed t, 1.5 m above the ground, turning at turn_rate rad/s.
  float speed = 5, drift = 1.5f, turn_rate = 0.08f;
  FixtureScene();
  Eigen::Matrix4f camera(double t) const;  // camera to world
  // Exact ground truth, one window, every frame observed.
  Prediction render() const;
  // Distance from a world point to the nearest static surface (ground or a static box) at any time.
  float static_surface_distance(const Eigen::Vector3f& p) const;
};

struct WindowCut {
  int size = 6, stride = 4, future = 0;
  float depth_noise = 0;       // relative Gaussian noise on local points (sigma as a fraction of depth)
  float outlier_fraction = 0;  // pixels whose depth is scaled by U(0.3, 3)
  uint32_t seed = 7;
};

// Windows of ground truth, each in its own frame: window w's maps are S_w^-1 of the truth, S_w a random
// similarity (scale 0.5..2, any rotation). The true S_w are returned (window to truth world).
Prediction cut_into_windows(const Prediction& gt, const WindowCut& cut, std::vector<Eigen::Matrix4f>* window_to_truth = nullptr);

// The similarity from a fused scene's world frame (its first observed camera, in window 0's units) to
// the truth world, for windows cut by cut_into_windows: S_0 * (window 0 to world)^-1.
fusion::Sim3 scene_to_truth(const Scene4D& scene, const std::vector<Eigen::Matrix4f>& window_to_truth);

// (frame index, camera centre) of every observed camera of a fused scene, for trajectory_ate.
std::vector<std::pair<int, Eigen::Vector3f>> observed_centres(const Scene4D& scene);

// Sim(3) Umeyama ATE of camera centres against ground truth, matched by frame index.
double trajectory_ate(const std::vector<std::pair<int, Eigen::Vector3f>>& estimate, const Prediction& gt);

}  // namespace lfg::test
