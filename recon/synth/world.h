#pragma once
// The synthetic driving world: a seeded procedural street (road with lane markings, sidewalks,
// buildings, trees, traffic lights and signs, parked and moving cars, walking pedestrians) seen by
// an ego camera that drives along it with speed changes and a lane change. Frames are ray cast on
// the CPU, so every pixel has exact ground truth: depth, camera-local and world points, class,
// instance, motion and confidence.
//
// Ground-truth rules (see render_synthetic_clip):
//  - world frame: OpenCV-like axes at the start of the street (x right, y down, z along the road),
//    origin on the road surface; poses are camera-to-world with OpenCV camera axes;
//  - sky pixels: local point at depth kSkyDepth along the pixel's ray, confidence 0, class sky,
//    instance 0, motion 0; every other pixel has confidence 1;
//  - motion is 1 exactly on pixels of objects that move in the world frame (driving cars, walking
//    pedestrians); parked cars, standing pedestrians and all street furniture are 0;
//  - instance ids: 0 for road, sidewalk, ground and sky; 1.. for objects (SynthClip::objects).
//
// Deterministic: the same options give byte-identical output for any thread count.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "recon/prediction.h"
#include "recon/semantics.h"

namespace lfg {

inline constexpr float kSkyDepth = 1000.0f;  // depth given to sky pixels (metres, confidence 0)

struct SynthOptions {
  uint64_t seed = 0;
  int frames = 60;
  double hz = 10;
  int width = 518, height = 294;
  int threads = 2;  // rows are split over threads; the output does not depend on the count
  // A different camera per seed, drawn from its own stream of the seed (the street stays the same):
  // horizontal field of view 60-95 degrees, height 1.2-2.0 m above the road, pitch 1 degree up to
  // 5 degrees down. Off: the 75-degree camera 1.55 m up, pitched 1.15 degrees down, of every clip
  // so far. For training a model that must meet real cameras (issue 13 item 2).
  bool vary_camera = false;
  // A different light per seed, from another stream of the seed: the time of day (sun 5 to 60 degrees
  // up; a low sun is warmer and dimmer, its sky paler), and one clip in four overcast (a grey sky and
  // clouds, a weak sun). Geometry, semantics and motion stay exactly those of the same seed without it.
  bool vary_light = false;
};

// One object of the world, indexed by its instance id.
struct SynthObject {
  int32_t instance = 0;
  SemanticClass semantic = SemanticClass::Background;  // main class (poles of lights and signs are background)
  bool moving = false;  // moves in the world frame during the clip
  std::string kind;     // "car", "pedestrian", "building", "tree", "traffic light", "traffic sign"
};

struct SynthClip {
  Prediction gt;                    // kind GroundTruth, one window (0), every frame observed
  std::vector<cv::Mat> frames;      // the rendered RGB8 images (CV_8UC3), also in gt.frames[i].image
  Intrinsics K;                     // pinhole, pixel centres at 0..W-1
  std::vector<SynthObject> objects; // objects[i].instance == i + 1
};

// One ray cast into the world at a time.
struct SynthHit {
  bool sky = true;
  float distance = 0;        // along the (unit) ray direction
  Eigen::Vector3f point{0, 0, 0};  // world frame
  SemanticClass semantic = SemanticClass::Sky;
  int32_t instance = 0;
  bool moving = false;
};

// The procedural world for one seed: layout, object motion and the ego trajectory. Built once,
// queried at any time.
class SynthWorld {
 public:
  explicit SynthWorld(const SynthOptions& options);
  ~SynthWorld();
  SynthWorld(SynthWorld&&) noexcept;
  SynthWorld& operator=(SynthWorld&&) noexcept;

  const SynthOptions& options() const;
  Intrinsics intrinsics() const;
  double frame_time(int frame) const { return frame / options().hz; }
  Eigen::Matrix4f camera_pose(double time) const;  // camera-to-world
  const std::vector<SynthObject>& objects() const;

  // Casts a ray (world frame, direction need not be unit) at time t. Slow per call (it poses the
  // world each time); meant for tests. Rendering uses the same code per frame.
  SynthHit trace(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction, double time) const;

  // Renders one frame into a ground-truth PredictedFrame (all maps filled) at the options' size.
  PredictedFrame render_frame(int frame) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Renders options.frames frames. Throws lfg::Error when frames <= 0, the size is not positive or
// hz is not positive.
SynthClip render_synthetic_clip(const SynthOptions& options);

}  // namespace lfg
