#pragma once
// What the viewer's measuring tool measures, as plain functions of the scene (no GL, no ImGui): the
// straight distance between two picked points, a point's height above the road under it, and how fast
// a picked moving object went, in the scene's units and, when the scene has a metric scale
// (Scene4D::metres_per_unit, scene.json "units"), in metres and km/h. A scene stores no road: it is
// fitted where it is asked about, to the static cloud's road points around that place, because a
// street is rarely one plane over a whole drive but is one over a few metres.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "recon/scene.h"

namespace lfg::ui {

// The scene's up direction: the mean of its observed cameras' up axes (-y, OpenCV axes), since a dash
// camera rides level with the road; the world's -y without cameras.
Eigen::Vector3f scene_up(const Scene4D& scene);

// A patch of road: the plane through POINT with unit NORMAL (towards the sky), fitted to SUPPORT road
// points at most RADIUS from the place asked about, measured along the ground.
struct RoadPatch {
  Eigen::Vector3f point{0, 0, 0}, normal{0, -1, 0};
  int support = 0;
  float radius = 0;
};

struct RoadFitOptions {
  int neighbours = 200;     // at least the road points this many nearest along the ground are fitted
  // ... and at least those within this many voxels (Scene4D::voxel_size): a fused real road is a few
  // layers of points from frames whose depths disagree a little, so a patch as small as 200 points
  // (0.3 m across on the highway) tilts with their noise; 2 m across it does not.
  float radius_voxels = 50;
  int min_support = 20;     // fewer road points (or inliers): no road there
  float max_tilt_deg = 25;  // a plane steeper than this against UP is not a road (a curb, a ramp of noise)
};

// The road under P: the least-squares plane of the static cloud's road-class points nearest P along the
// ground (their height ignored; RoadFitOptions says how many), fitted again to those within 3 robust
// deviations of the first plane,
// so a stray point of a car labelled road does not tilt it. None when there are too few road points or
// the plane tilts too far from UP (scene_up).
std::optional<RoadPatch> road_under(const Scene4D& scene, const Eigen::Vector3f& p, const Eigen::Vector3f& up,
                                    const RoadFitOptions& options = {});

// P's height above the patch along its normal (negative below it), and the foot of that perpendicular.
float height_above(const RoadPatch& road, const Eigen::Vector3f& p);
Eigen::Vector3f foot_on(const RoadPatch& road, const Eigen::Vector3f& p);

// One end of a measurement: a point picked in the 3D view, at the cursor time it was picked at.
struct MeasureEnd {
  Eigen::Vector3f position{0, 0, 0};
  double time = 0;
  int instance = -1;    // the moving object it lies on (Scene4D::instances), -1 for none
  bool moving = false;  // a moving thing's point (of a dynamic frame), its object known or not
};

enum class MeasureKind { TwoPoints, PointToRoad };

// Lengths in scene units, speeds in scene units per second.
struct Measurement {
  MeasureKind kind = MeasureKind::TwoPoints;
  MeasureEnd a, b;            // PointToRoad: B is A's foot on the road
  double distance = 0;        // |B - A|
  double along_ground = 0;    // TwoPoints: B - A across the scene's up direction (a dash period, a car's length)
  double rise = 0;            // TwoPoints: B above A along up; PointToRoad: A above the road (signed)
  // The moving objects at the ends: their speeds at the times they were picked (instance_track.h).
  std::optional<double> speed_a, speed_b;
  // Two ends picked at different times, one of them moving (a car clicked, the cursor moved, the car
  // clicked again): the distance over the time between them. Static points stay where they are, so
  // between two of them a time says nothing.
  std::optional<double> pace;
};

Measurement measure_between(const Scene4D& scene, const MeasureEnd& a, const MeasureEnd& b);
// None when no road is found under A.
std::optional<Measurement> measure_to_road(const Scene4D& scene, const MeasureEnd& a,
                                           const RoadFitOptions& options = {});

// In the scene's units: "12.3 m" (metric scenes) or "12.3 units" (the model's own); speeds "36.0 km/h"
// or "10.0 units/s". Three significant digits, at least two decimals below 10.
std::string length_text(double units, const Scene4D& scene);
std::string speed_text(double units_per_second, const Scene4D& scene);
// The short words by the ruler in the 3D view: "12.0 m" or "1.50 m above the road".
std::string measurement_label(const Measurement& m, const Scene4D& scene);
// The measure panel's line: the label, then the parts and speeds, e.g.
// "12.0 m: 12.0 m along the ground, rise 0.00 m; object 3 at 36.0 km/h" (with each end's time when the
// ends were picked at different times, then the pace between them).
std::string measurement_text(const Measurement& m, const Scene4D& scene);

}  // namespace lfg::ui
