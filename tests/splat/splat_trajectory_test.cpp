// TUM and COLMAP exports parse back to the scene's poses (COLMAP's world-to-camera inversion
// included), one pose per frame, with the images and points a 3DGS trainer reads.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "recon/error.h"
#include "splat/colmap_export.h"
#include "splat/tum_export.h"
#include "tests/common/test_support.h"
#include "tests/splat/splat_test_scene.h"

namespace lfg::splat {
namespace {
namespace fs = std::filesystem;

// Non-comment lines of a text file; empty lines kept (images.txt needs them).
std::vector<std::string> data_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (line.empty() || line[0] != '#') lines.push_back(line);
  return lines;
}

void expect_pose(const Eigen::Matrix4f& expected, const Eigen::Vector3d& centre, const Eigen::Quaterniond& cam_to_world) {
  EXPECT_TRUE(centre.isApprox(expected.topRightCorner<3, 1>().cast<double>(), 1e-6)) << centre.transpose();
  EXPECT_TRUE(cam_to_world.toRotationMatrix().isApprox(expected.topLeftCorner<3, 3>().cast<double>(), 1e-6));
}

TEST(SplatTum, ObservedAndPredictedTrajectoriesParseBack) {
  const Scene4D scene = test::small_scene();
  const fs::path dir = test::scratch_dir("tum");
  EXPECT_EQ(write_tum_trajectory(dir / "observed.txt", scene, false), 4u);
  const std::vector<std::string> lines = data_lines(dir / "observed.txt");
  ASSERT_EQ(lines.size(), 4u);  // frame 3 seen by two windows: one line
  for (size_t f = 0; f < lines.size(); ++f) {
    std::istringstream words(lines[f]);
    double time, tx, ty, tz, qx, qy, qz, qw;
    ASSERT_TRUE(words >> time >> tx >> ty >> tz >> qx >> qy >> qz >> qw) << lines[f];
    EXPECT_NEAR(time, 0.1 * static_cast<double>(f), 1e-12);
    EXPECT_NEAR(Eigen::Vector4d(qx, qy, qz, qw).norm(), 1.0, 1e-6);
    expect_pose(scene.cameras[f].cam_to_world, {tx, ty, tz}, Eigen::Quaterniond(qw, qx, qy, qz));
  }
  EXPECT_EQ(write_tum_trajectory(dir / "predicted.txt", scene, true), 1u);
  const std::vector<std::string> predicted = data_lines(dir / "predicted.txt");
  ASSERT_EQ(predicted.size(), 1u);
  std::istringstream words(predicted[0]);
  double time, tx, ty, tz, qx, qy, qz, qw;
  ASSERT_TRUE(words >> time >> tx >> ty >> tz >> qx >> qy >> qz >> qw);
  EXPECT_NEAR(time, 0.5, 1e-12);
  expect_pose(test::camera_pose(0.15f, 1, 3), {tx, ty, tz}, Eigen::Quaterniond(qw, qx, qy, qz));  // from frame 3
}

TEST(SplatColmap, ModelParsesBackToTheCameraPoses) {
  const Scene4D scene = test::small_scene();
  const fs::path root = test::scratch_dir("colmap") / "colmap";
  const ColmapSummary summary = write_colmap_model(root, scene);
  EXPECT_EQ(summary.images, 4u);
  EXPECT_EQ(summary.images_written, 4u);
  EXPECT_EQ(summary.points, scene.static_cloud.size());

  const std::vector<std::string> cameras = data_lines(root / "sparse/0/cameras.txt");
  ASSERT_EQ(cameras.size(), 4u);
  EXPECT_EQ(cameras[0], "1 PINHOLE 64 48 100 110 32 24");  // principal point + half a pixel

  const std::vector<std::string> images = data_lines(root / "sparse/0/images.txt");
  ASSERT_EQ(images.size(), 8u);
  for (size_t f = 0; f < 4; ++f) {
    std::istringstream words(images[2 * f]);
    int id, camera_id;
    double qw, qx, qy, qz, tx, ty, tz;
    std::string name;
    ASSERT_TRUE(words >> id >> qw >> qx >> qy >> qz >> tx >> ty >> tz >> camera_id >> name) << images[2 * f];
    EXPECT_EQ(id, static_cast<int>(f) + 1);
    EXPECT_EQ(camera_id, id);
    EXPECT_EQ(name, colmap_image_name(static_cast<int>(f)));
    EXPECT_EQ(images[2 * f + 1], "");  // no 2-D observations
    // x_cam = R x_world + t: the camera centre is -Rᵀt and the camera-to-world rotation Rᵀ.
    const Eigen::Matrix3d r = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    const Eigen::Vector3d t(tx, ty, tz);
    expect_pose(scene.cameras[f].cam_to_world, -r.transpose() * t, Eigen::Quaterniond(r.transpose()));
    const Eigen::Vector3d world = scene.cameras[f].cam_to_world.topLeftCorner<3, 3>().cast<double>() *
                                      Eigen::Vector3d(0.1, 0.2, 3) +
                                  scene.cameras[f].cam_to_world.topRightCorner<3, 1>().cast<double>();
    EXPECT_TRUE((r * world + t).isApprox(Eigen::Vector3d(0.1, 0.2, 3), 1e-6));  // back into the camera

    const cv::Mat png = cv::imread((root / "images" / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(png.empty());
    EXPECT_EQ(png.cols, 64);
    EXPECT_EQ(png.at<cv::Vec3b>(5, 5), cv::Vec3b(static_cast<uchar>(50 * f), 100, 200));  // BGR of RGB (200,100,50f)
  }

  const std::vector<std::string> points = data_lines(root / "sparse/0/points3D.txt");
  ASSERT_EQ(points.size(), scene.static_cloud.size());
  std::istringstream words(points[33]);
  int id, r, g, b;
  double x, y, z, error;
  ASSERT_TRUE(words >> id >> x >> y >> z >> r >> g >> b >> error);
  EXPECT_EQ(id, 34);
  EXPECT_TRUE(Eigen::Vector3d(x, y, z).isApprox(scene.static_cloud.position[33].cast<double>(), 1e-7));
  EXPECT_EQ(r, scene.static_cloud.color[33][0]);
  EXPECT_EQ(b, scene.static_cloud.color[33][2]);
}

TEST(SplatColmap, IntrinsicsFollowAFrameKeptAtAnotherResolution) {
  Scene4D scene = test::small_scene();
  scene.cameras[1].image = cv::Mat(96, 128, CV_8UC3, cv::Scalar(1, 2, 3));  // twice the 64x48 of the maps
  const fs::path root = test::scratch_dir("colmap_resolution") / "colmap";
  write_colmap_model(root, scene);
  const std::vector<std::string> cameras = data_lines(root / "sparse/0/cameras.txt");
  ASSERT_EQ(cameras.size(), 4u);
  EXPECT_EQ(cameras[0], "1 PINHOLE 64 48 100 110 32 24");
  EXPECT_EQ(cameras[1], "2 PINHOLE 128 96 200 220 64 48");
  EXPECT_EQ(cv::imread((root / "images" / colmap_image_name(1)).string()).cols, 128);
  // Without images the model describes the maps' resolution.
  const fs::path bare = test::scratch_dir("colmap_no_images") / "colmap";
  write_colmap_model(bare, scene, {false});
  EXPECT_EQ(data_lines(bare / "sparse/0/cameras.txt")[1], "2 PINHOLE 64 48 100 110 32 24");
  EXPECT_FALSE(fs::exists(bare / "images"));
}

TEST(SplatColmap, CameraWithoutIntrinsicsIsANamedError) {
  Scene4D scene = test::small_scene();
  scene.cameras[2].intrinsics = {};
  const fs::path root = test::scratch_dir("colmap_bad") / "colmap";
  try {
    write_colmap_model(root, scene, {false});
    ADD_FAILURE() << "exported a camera without intrinsics";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cameras.txt: frame 2 has no intrinsics"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(root / "sparse/0/cameras.txt"));
  EXPECT_FALSE(fs::exists(root / "sparse/0/images.txt"));
}

}  // namespace
}  // namespace lfg::splat
