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
