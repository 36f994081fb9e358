#pragma once
// The observed frames' depth from the road they show (`--depth road`): what a driving scene gives for
// free where a small model's depth fails. The road is a plane (ground_height.h's fit to the nearer
// half of the road, where a model's depth is closest to right), so a road pixel's depth is where its ray
// meets that plane; a vehicle or a person stands on the road, so its pixels take the depth of their
// column's foot (road_contact_depth.h, the stixel model). Everything else keeps the model's depth,
// and each changed pixel moves along its own ray, so the image it came from is unchanged.
//
// Why: against kitti-raw-lidar's LiDAR the street students' depth, relative to the clip's median
// scale, falls from 0.79 of the truth at 0-8 m to 0.30 at 40-80 m on the road and from 1.26 to 0.23
// on cars (lfg-street-7), and road and cars are 94 % of the LiDAR's pixels there. Predicted frames
// keep the model's depth: they have no image to segment.
//
// The student's road-geometry loss (recon/train/road_geometry_loss.h) trains towards the same depths,
// road_depth_targets below, so what the student learns and what `--depth road` sets are one rule.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "recon/fusion/ground_height.h"
#include "recon/prediction.h"

namespace lfg::fusion {

struct RoadDepthOptions {
  // The plane is fitted to the nearer half of the road pixels; a dash camera looks along the road, so
  // its normal is within 10 degrees of the camera's up axis (lfg-street-8's first run let a free plane
  // fit make the near road a wall). Where RANSAC finds no plane that close, the least-squares plane
  // of the nearer road is turned to 10 degrees, so a road made a wall still gets a road's depths.
  GroundOptions ground = [] {
    GroundOptions g;
    g.max_tilt_deg = 10;
    return g;
  }();
  float depth_jump = 0.05f;  // object_regions.h: a car behind another is another object
  int min_pixels = 20;       // smaller regions keep the model's depth
  // A ray that meets the plane beyond this many times the road's median depth is at the horizon,
  // where the intersection swings with a tenth of a degree of the fit: that road keeps the model's.
  double max_depth_over_median = 30;
};

struct RoadDepthReport {
  int frames = 0;          // observed frames with semantics
  int frames_with_road = 0;  // of them, with a road plane
  size_t road_pixels = 0, object_pixels = 0;  // pixels given the road's depth
};

// One frame's road: its plane by the rule above (the nearer half of its road pixels, RANSAC within
// options.ground.max_tilt_deg, else the least-squares plane turned to it) and the median depth of its
// road pixels. plane.ok is false where the frame shows too little road. `--depth road` and the camera's
// travel read off the road (road_travel.h) both use it.
struct FrameRoad {
  GroundFit plane;
  float median_depth = 0;
};
FrameRoad frame_road(const std::vector<float>& local_points, const uint8_t* classes, int width, int height,
                     const GroundOptions& ground);

// The depth the road gives each pixel of one frame, 0 where it gives none: LOCAL_POINTS W*H*3 in the
// camera frame, CLASSES W*H (SemanticClass; any other value is a pixel of unknown class). All zero
// when the frame has no road plane.
std::vector<float> road_depth_targets(const std::vector<float>& local_points, const uint8_t* classes, int width,
                                      int height, const RoadDepthOptions& options = {});

// Sets the observed frames' local and world points (semantics required; frames without them are left
// as they are). Records "depth": "road" in the prediction's options.
RoadDepthReport apply_road_depth(Prediction& prediction, const RoadDepthOptions& options = {});

}  // namespace lfg::fusion
