// Camera and interaction maths (no GL): known answers for projection, orbit, pan, zoom, fly, follow,
// frame cameras and frustum picking.
#include <gtest/gtest.h>

#include <array>

#include <Eigen/Geometry>

#include "render/camera.h"

namespace lfg::render {
namespace {

Camera test_camera() {
  Camera cam;
  cam.width = 160;
  cam.height = 96;
  cam.intrinsics = {100, 110, 79.5f, 47.5f};
  cam.cam_to_world = look_at({1, -2, -5}, {0, 0, 3});
  return cam;
}

TEST(RenderCamera, GlProjectionLandsOnOpenCvPixelCentres) {
  const Camera cam = test_camera();
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(0, 0, 3), Eigen::Vector3f(1.5f, 0.7f, 2), Eigen::Vector3f(-2, 1, 8)}) {
    const auto pix = cam.project(p);
    ASSERT_TRUE(pix);
    const Eigen::Vector4f clip = cam.view_projection() * p.homogeneous();
    const Eigen::Vector3f ndc = clip.head<3>() / clip.w();
    // GL window coordinates of the OpenCV pixel centre (u, v): (u + 0.5, H - v - 0.5).
    EXPECT_NEAR((ndc.x() + 1) / 2 * cam.width, pix->x() + 0.5f, 1e-3);
    EXPECT_NEAR((1 - ndc.y()) / 2 * cam.height, pix->y() + 0.5f, 1e-3);
    EXPECT_GT(ndc.z(), -1);
    EXPECT_LT(ndc.z(), 1);
  }
  Camera c = test_camera();
  c.cam_to_world.setIdentity();
  const Eigen::Vector4f near_clip = c.view_projection() * Eigen::Vector4f(0, 0, c.near_plane, 1);
  const Eigen::Vector4f far_clip = c.view_projection() * Eigen::Vector4f(0, 0, c.far_plane, 1);
  EXPECT_NEAR(near_clip.z() / near_clip.w(), -1, 1e-4);
  EXPECT_NEAR(far_clip.z() / far_clip.w(), 1, 1e-4);
}

TEST(RenderCamera, LookAtKeepsOpenCvAxes) {
  const Eigen::Matrix4f pose = look_at({0, 0, 0}, {0, 0, 5});
  EXPECT_TRUE((pose.topLeftCorner<3, 3>().isIdentity(1e-6f)));
  const Eigen::Matrix3f r = look_at({1, -2, 3}, {4, 1, -2}).topLeftCorner<3, 3>();
  EXPECT_TRUE((r.transpose() * r).isIdentity(1e-5f));
  EXPECT_NEAR(r.determinant(), 1, 1e-5);
}

TEST(RenderCamera, OrbitPlacesTheEyeAroundTheTarget) {
  OrbitView v;
  v.target = {1, 0, 2};
  v.distance = 4;
  v.elevation_deg = 0;
  v.azimuth_deg = 0;
  Eigen::Matrix4f pose = orbit_pose(v);
  EXPECT_TRUE((pose.topRightCorner<3, 1>().isApprox(Eigen::Vector3f(1, 0, -2), 1e-5f)));
  EXPECT_TRUE((pose.block<3, 1>(0, 2).isApprox(Eigen::Vector3f::UnitZ(), 1e-5f)));
  v = orbit(v, 90, 0);  // now looking along +x from the -x side
  pose = orbit_pose(v);
  EXPECT_TRUE((pose.topRightCorner<3, 1>().isApprox(Eigen::Vector3f(-3, 0, 2), 1e-5f)));
  v = orbit(v, 0, 30);  // from above: up is -y
  pose = orbit_pose(v);
  EXPECT_NEAR(pose(1, 3), -4 * std::sin(30 * M_PI / 180), 1e-5);
  EXPECT_NEAR((pose.topRightCorner<3, 1>() - v.target).norm(), 4, 1e-5);
  EXPECT_EQ(orbit(v, 0, 200).elevation_deg, 89);
}

TEST(RenderCamera, PanMovesTheTargetWithTheCursor) {
  OrbitView v;
  v.target = {0, 0, 10};
  v.distance = 6;
  v.elevation_deg = 25;
  v.azimuth_deg = 40;
  const Camera before = orbit_camera(v, 160, 96);
  const Camera after = orbit_camera(pan(v, 12, -7, 96), 160, 96);
  const auto pix_before = before.project(v.target), pix_after = after.project(v.target);
  ASSERT_TRUE(pix_before && pix_after);
  EXPECT_NEAR(pix_after->x() - pix_before->x(), 12, 1e-3);
  EXPECT_NEAR(pix_after->y() - pix_before->y(), -7, 1e-3);
}

TEST(RenderCamera, ZoomDividesTheDistanceWithinLimits) {
  OrbitView v;
  v.distance = 10;
  EXPECT_FLOAT_EQ(zoom(v, 2).distance, 5);
  EXPECT_FLOAT_EQ(zoom(v, 0.5f).distance, 20);
  EXPECT_FLOAT_EQ(zoom(v, 1000, 0.5f).distance, 0.5f);
  EXPECT_FLOAT_EQ(zoom(v, -1).distance, 10);  // nonsense factors change nothing
}

TEST(RenderCamera, FlyMovesAlongItsAxesAndTurnsWithoutRoll) {
  const Eigen::Matrix4f start = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f p = fly(start, {0, 0, 2}, 0, 0);
  EXPECT_TRUE((p.topRightCorner<3, 1>().isApprox(Eigen::Vector3f(0, 0, 2))));
  p = fly(start, Eigen::Vector3f::Zero(), 90, 0);  // turn right: forward becomes +x
  EXPECT_TRUE((p.block<3, 1>(0, 2).isApprox(Eigen::Vector3f::UnitX(), 1e-5f)));
  p = fly(start, Eigen::Vector3f::Zero(), 0, 10);  // look up: forward gains -y
  EXPECT_NEAR(p(1, 2), -std::sin(10 * M_PI / 180), 1e-5);
  EXPECT_NEAR(p(1, 0), 0, 1e-6);  // the right axis stays horizontal (no roll)
  p = fly(start, Eigen::Vector3f::Zero(), 0, 95);  // would pass the vertical: pitch dropped
  EXPECT_TRUE((p.block<3, 1>(0, 2).isApprox(Eigen::Vector3f::UnitZ(), 1e-5f)));
}

// Zooming toward the cursor keeps what is under it at its pixel, and divides the distance as zoom does.
TEST(RenderCamera, ZoomTowardTheCursorKeepsItsPointUnderIt) {
  OrbitView view;
  view.target = {1, 0, 8};
  view.azimuth_deg = 30;
  view.elevation_deg = 25;
  view.distance = 12;
  const Camera before = orbit_camera(view, 320, 200);
  const Ray ray = pixel_ray(before, 40, 170);  // near the bottom-left corner
  const OrbitView zoomed = zoom_toward(view, 2, ray);
  EXPECT_FLOAT_EQ(zoomed.distance, 6);
  // The point the ray meets on the target's plane facing the camera.
  const Eigen::Vector3f eye = before.cam_to_world.topRightCorner<3, 1>();
  const Eigen::Vector3f forward = (view.target - eye).normalized();
  const Eigen::Vector3f p = ray.origin + ((view.target - ray.origin).dot(forward) / ray.direction.dot(forward)) * ray.direction;
  const auto at = orbit_camera(zoomed, 320, 200).project(p);
  ASSERT_TRUE(at.has_value());
  EXPECT_NEAR(at->x(), 40, 1e-2);
  EXPECT_NEAR(at->y(), 170, 1e-2);
  EXPECT_GT((zoomed.target - view.target).norm(), 1) << "the target moved toward the cursor";
  // Through the centre it is the plain zoom.
  const OrbitView centred = zoom_toward(view, 2, pixel_ray(before, 159.5f, 99.5f));
  EXPECT_LT((centred.target - view.target).norm(), 1e-3);
}

TEST(RenderCamera, FollowEgoSitsBehindAndAbove) {
  Eigen::Matrix4f ego = Eigen::Matrix4f::Identity();
  ego.topRightCorner<3, 1>() = Eigen::Vector3f(2, 0, 5);
  const Eigen::Matrix4f chase = follow_ego(ego, 8, 3, 6);
  EXPECT_TRUE((chase.topRightCorner<3, 1>().isApprox(Eigen::Vector3f(2, -3, -3), 1e-5f)));
  const Eigen::Vector3f expected_dir = Eigen::Vector3f(0, 3, 14).normalized();
  EXPECT_TRUE((chase.block<3, 1>(0, 2).isApprox(expected_dir, 1e-5f)));
}

TEST(RenderCamera, FrameCameraRescalesIntrinsicsAboutTheCentre) {
  const Intrinsics k{300, 300, 259, 146.5f};  // a 518x294 frame
  const Camera same = camera_through_frame(Eigen::Matrix4f::Identity(), k, 518, 294, 518, 294);
  EXPECT_FLOAT_EQ(same.intrinsics.cx, 259);
  EXPECT_FLOAT_EQ(same.intrinsics.fx, 300);
  const Camera doubled = camera_through_frame(Eigen::Matrix4f::Identity(), k, 518, 294, 1036, 588);
  EXPECT_FLOAT_EQ(doubled.intrinsics.fx, 600);
  EXPECT_FLOAT_EQ(doubled.intrinsics.cx, 2 * (259 + 0.5f) - 0.5f);
  // A square viewport covers the frame: the image centre stays the centre.
  const Intrinsics centred{300, 300, 258.5f, 146.5f};
  const Camera square = camera_through_frame(Eigen::Matrix4f::Identity(), centred, 518, 294, 200, 200);
  EXPECT_NEAR(square.intrinsics.cx, 99.5f, 1e-4);
  EXPECT_NEAR(square.intrinsics.cy, 99.5f, 1e-4);
}

TEST(RenderCamera, ALetterboxedFrameShowsTheWholeFrameAndNoMore) {
  const Intrinsics k{300, 300, 258.5f, 146.5f};  // a 518x294 frame, centred
  // A square viewport: the frame's full width fits, with bars above and below.
  const Camera cam = camera_through_frame(Eigen::Matrix4f::Identity(), k, 518, 294, 200, 200, FrameFit::Letterbox);
  const Eigen::Vector4f r = frame_rect(518, 294, 200, 200, FrameFit::Letterbox);
  EXPECT_NEAR(r[0], 0, 1e-4);
  EXPECT_NEAR(r[2], 200, 1e-4);
  EXPECT_NEAR(r[3] - r[1], 200 * 294.0f / 518, 1e-3);
  EXPECT_NEAR(r[1] + r[3], 200, 1e-3);  // centred
  // The frame's corner rays land on the rectangle's corners.
  for (const auto& [u, v, eu, ev] : {std::array<float, 4>{-0.5f, -0.5f, r[0], r[1]}, {517.5f, 293.5f, r[2], r[3]}}) {
    const Eigen::Vector3f p((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1);
    const auto pix = cam.project(p);
    ASSERT_TRUE(pix);
    EXPECT_NEAR(pix->x() + 0.5f, eu, 1e-3);  // pixel centres vs edges
    EXPECT_NEAR(pix->y() + 0.5f, ev, 1e-3);
  }
  // Cover fills the viewport instead: the frame's rectangle is larger than it.
  const Eigen::Vector4f c = frame_rect(518, 294, 200, 200, FrameFit::Cover);
  EXPECT_NEAR(c[1], 0, 1e-4);
  EXPECT_LT(c[0], 0);
}

TEST(RenderCamera, PixelRayPassesThroughTheProjectedPoint) {
  const Camera cam = test_camera();
  const Eigen::Vector3f p(0.5f, 0.3f, 4);
  const auto pix = cam.project(p);
  ASSERT_TRUE(pix);
  const Ray ray = pixel_ray(cam, pix->x(), pix->y());
  const Eigen::Vector3f to_p = p - ray.origin;
  EXPECT_NEAR(to_p.normalized().dot(ray.direction), 1, 1e-6);
}

TEST(RenderCamera, PickFrustumReturnsTheNearestHit) {
  FrustumShape near_f, far_f;
  for (FrustumShape* f : {&near_f, &far_f}) {
    f->intrinsics = {50, 50, 31.5f, 23.5f};
    f->width = 64;
    f->height = 48;
    f->depth = 1;
  }
  near_f.cam_to_world(2, 3) = 3;
  far_f.cam_to_world(2, 3) = 10;
  const std::vector<FrustumShape> frustums = {far_f, near_f};
  const Ray ray{{0, 0, -5}, {0, 0, 1}};  // straight through both image planes
  EXPECT_EQ(pick_frustum(ray, frustums), 1);
  const Ray miss{{5, 0, -5}, {0, 0, 1}};
  EXPECT_EQ(pick_frustum(miss, frustums), -1);
  const Ray side{{0.2f, -5, 3.5f}, {0, 1, 0}};  // through the near pyramid's top and bottom faces
  EXPECT_EQ(pick_frustum(side, frustums), 1);
}

}  // namespace
}  // namespace lfg::render
