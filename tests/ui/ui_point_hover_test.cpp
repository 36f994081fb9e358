// The hover read-out's words for each kind of point.
#include <gtest/gtest.h>

#include "ui/point_hover.h"

namespace lfg::ui {
namespace {

TEST(UiPointHover, SaysWhatThePointIsAndWhereItCameFrom) {
  render::PickedPoint p;
  p.label = 1;
  p.confidence = 0.823f;
  p.distance = 12.34f;
  p.frames = 5;
  p.observations = 12;
  EXPECT_EQ(hover_text(p), "vehicle, confidence 0.82, 12.3 from the camera\nstatic: fused from 5 frames (12 pixels)");
  p.set = render::PointSet::Moving;
  p.frame_index = 37;
  p.instance = 3;
  EXPECT_EQ(hover_text(p), "vehicle, confidence 0.82, 12.3 from the camera\nmoving, in observed frame 37, object 3");
  // With its scene: object 3 drove 4 units in 2 s (3 m, then 1 m; a predicted pose is no part of it).
  Scene4D scene;
  scene.instances.resize(4);
  DynamicInstance& car = scene.instances[3];
  car.label = 1;
  car.times = {1.0, 2.0, 3.0, 2.5};
  car.frame_index = {10, 20, 30, 25};
  car.is_future = {false, false, false, true};
  car.object_to_world.assign(4, Eigen::Matrix4f::Identity());
  car.object_to_world[1](2, 3) = 3;
  car.object_to_world[2](2, 3) = 4;
  car.object_to_world[3](2, 3) = 9;
  EXPECT_EQ(hover_text(p, &scene), "vehicle, confidence 0.82, 12.3 from the camera\nmoving, in observed frame 37, object 3"
                                   "\nobject 3: vehicle, 2 units/s over 4 units (frames 10-30)");
  scene.metres_per_unit = 1;  // a metric scene: km/h and metres
  EXPECT_EQ(hover_text(p, &scene), "vehicle, confidence 0.82, 12.3 from the camera\nmoving, in observed frame 37, object 3"
                                   "\nobject 3: vehicle, 7.2 km/h over 4 m (frames 10-30)");
  p.is_future = true;
  p.predicted_from = 35;
  p.instance = -1;
  EXPECT_EQ(hover_text(p), "vehicle, confidence 0.82, 12.3 from the camera\nmoving, in frame 37 as predicted from frame 35");
  p.set = render::PointSet::Predicted;
  p.frames = 1;
  EXPECT_EQ(hover_text(p), "vehicle, confidence 0.82, 12.3 from the camera\npredicted static: fused from 1 predicted frame");
}

}  // namespace
}  // namespace lfg::ui
