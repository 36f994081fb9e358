// export_all writes the documented folder layout; the point-cloud PLY and the PLY sequence carry
// the scene's points and the moving object at each frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "recon/error.h"
#include "splat/export_all.h"
#include "splat/init_from_scene.h"
#include "splat/ply_3dgs.h"
#include "splat/ply_header.h"
#include "tests/common/test_support.h"
#include "tests/splat/splat_test_scene.h"

namespace lfg::splat {
namespace {
namespace fs = std::filesystem;

TEST(SplatExportAll, WritesEveryFormatAndNoTemporaryFiles) {
  const Scene4D scene = test::small_scene();
  const GaussianScene splats = init_from_scene(scene);
  const fs::path dir = test::scratch_dir("export_all") / "out";
  const std::vector<ExportedFile> files = export_all(scene, splats, dir);
  std::set<std::string> names;
  for (const ExportedFile& f : files) {
    EXPECT_TRUE(fs::exists(f.path)) << f.path;
    EXPECT_FALSE(f.description.empty());
    names.insert(f.path.filename().string());
  }
  EXPECT_EQ(names, (std::set<std::string>{"splats_static.ply", "splats_static.splat", "splats_sequence",
                                          "cloud_static.ply", "cloud_predicted.ply", "cloud_dynamic.ply", "scene.glb",
                                          "trajectory_observed.txt", "trajectory_predicted.txt", "colmap"}));
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  EXPECT_EQ(fs::file_size(dir / "splats_static.splat"), 32 * scene.static_cloud.size());
  EXPECT_EQ(read_3dgs_ply(dir / "splats_static.ply").gaussians.size(), scene.static_cloud.size());
}

// A scene with a sky map writes it as sky.png, straight alpha (its map is premultiplied): a full texel
// as it is, a fading one with its colour back, an empty one transparent.
TEST(SplatExportAll, TheSkyMapIsAnEquirectangularPngWithStraightAlpha) {
  Scene4D scene = test::small_scene();
  scene.sky = cv::Mat(4, 8, CV_8UC4, cv::Scalar::all(0));
  scene.sky.at<cv::Vec4b>(0, 3) = {100, 150, 200, 255};
  scene.sky.at<cv::Vec4b>(1, 3) = {50, 75, 100, 128};  // half faded: (100, 150, 200) premultiplied
  const fs::path dir = test::scratch_dir("export_sky") / "out";
  const std::vector<ExportedFile> files = export_all(scene, init_from_scene(scene), dir);
  ASSERT_TRUE(std::any_of(files.begin(), files.end(), [](const ExportedFile& f) { return f.path.filename() == "sky.png"; }));
  const cv::Mat bgra = cv::imread((dir / "sky.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bgra.type(), CV_8UC4);
  ASSERT_EQ(bgra.size(), scene.sky.size());
  EXPECT_EQ(bgra.at<cv::Vec4b>(0, 3), cv::Vec4b(200, 150, 100, 255));
  const cv::Vec4b faded = bgra.at<cv::Vec4b>(1, 3);
  EXPECT_NEAR(faded[0], 200, 2);
  EXPECT_NEAR(faded[1], 150, 2);
  EXPECT_NEAR(faded[2], 100, 2);
  EXPECT_EQ(faded[3], 128);
  EXPECT_EQ(bgra.at<cv::Vec4b>(3, 0)[3], 0);
  ExportOptions without;
  without.sky = false;
  const fs::path other = test::scratch_dir("export_no_sky") / "out";
  export_all(scene, init_from_scene(scene), other, without);
  EXPECT_FALSE(fs::exists(other / "sky.png"));
}

TEST(SplatExportAll, SequenceHasOneFilePerFrameWithTheObjectInPlace) {
  const Scene4D scene = test::small_scene();
  const GaussianScene splats = init_from_scene(scene);
  const fs::path dir = test::scratch_dir("export_sequence");
  fs::create_directories(dir / "splats_sequence");
  std::ofstream(dir / "splats_sequence" / "frame_0099.ply") << "an earlier, longer export";
  std::ofstream(dir / "splats_sequence" / "notes.txt") << "not a frame: kept";
  ExportOptions options;
  options.sh_degree = 0;
  options.sequence_with_static = true;
  export_all(scene, splats, dir, options);
  std::vector<std::string> frames;
  for (const auto& entry : fs::directory_iterator(dir / "splats_sequence")) frames.push_back(entry.path().filename());
  std::sort(frames.begin(), frames.end());
  EXPECT_EQ(frames, (std::vector<std::string>{"frame_0000.ply", "frame_0001.ply", "frame_0002.ply", "frame_0003.ply",
                                              "notes.txt"}));
  const Ply3dgs frame2 = read_3dgs_ply(dir / "splats_sequence" / "frame_0002.ply");
  EXPECT_EQ(frame2.sh.degree, 0);
  const size_t n_static = scene.static_cloud.size(), n_car = scene.instances[0].points.size();
  ASSERT_EQ(frame2.gaussians.size(), n_static + n_car);
  for (size_t i = 0; i < n_car; ++i)  // the car at frame 2 is moved by (2, 0, 3)
    ASSERT_TRUE(frame2.gaussians[n_static + i].position.isApprox(
        scene.instances[0].points.position[i] + Eigen::Vector3f(2, 0, 3), 1e-6f));
}

// sequence_bytes is what the sequence then takes on disk, by default (moving splats only) and full-frame.
TEST(SplatExportAll, SequenceBytesAreTheFilesWritten) {
  const Scene4D scene = test::small_scene();
  const GaussianScene splats = init_from_scene(scene);
  for (const bool with_static : {false, true}) {
    ExportOptions options;
    options.sequence_with_static = with_static;
    const fs::path dir = test::scratch_dir(with_static ? "export_bytes_full" : "export_bytes_moving");
    export_all(scene, splats, dir, options);
    uint64_t written = 0;
    for (const auto& entry : fs::directory_iterator(dir / "splats_sequence")) written += fs::file_size(entry.path());
    EXPECT_EQ(sequence_bytes(scene, splats, options), written) << (with_static ? "full-frame" : "moving only");
    // 4 frames; each full frame holds 248 bytes more per static splat (headers differ by a few digits).
    if (with_static)
      EXPECT_NEAR(static_cast<double>(written),
                  static_cast<double>(sequence_bytes(scene, splats, {}) + 4 * splats.static_gaussians.size() * 248), 4 * 8);
  }
  ExportOptions none;
  none.sequence = false;
  EXPECT_EQ(sequence_bytes(scene, splats, none), 0u);
}

TEST(SplatExportAll, SequenceWithoutCamerasFollowsTheMovingPoints) {
  Scene4D scene = test::small_scene();
  scene.cameras.clear();
  ExportOptions options;  // the default: moving splats only
  const fs::path dir = test::scratch_dir("export_no_cameras");
  export_all(scene, init_from_scene(scene), dir, options);
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir / "splats_sequence")) ++files;
  EXPECT_EQ(files, 4u);
  EXPECT_EQ(read_3dgs_ply(dir / "splats_sequence" / "frame_0003.ply").gaussians.size(),
            scene.instances[0].points.size());  // moving splats only
  EXPECT_FALSE(fs::exists(dir / "trajectory_observed.txt"));
  EXPECT_FALSE(fs::exists(dir / "colmap"));
}

TEST(SplatExportAll, PointCloudPlyCarriesClassConfidenceFrameAndInstance) {
  const Scene4D scene = test::small_scene();
  const fs::path dir = test::scratch_dir("export_clouds");
  ExportOptions only_clouds;
  only_clouds.splat_ply = only_clouds.splat_binary = only_clouds.sequence = only_clouds.glb = only_clouds.tum =
      only_clouds.colmap = false;
  EXPECT_EQ(export_all(scene, init_from_scene(scene), dir, only_clouds).size(), 3u);

  std::ifstream in(dir / "cloud_dynamic.ply", std::ios::binary);
  const PlyHeader header = read_ply_header(in, "cloud_dynamic.ply");
  EXPECT_EQ(header.format, "binary_little_endian");
  ASSERT_EQ(header.elements.size(), 1u);
  std::vector<std::string> properties;
  for (const auto& p : header.elements[0].properties) properties.push_back(p.type + " " + p.name);
  EXPECT_EQ(properties, (std::vector<std::string>{"float x", "float y", "float z", "uchar red", "uchar green",
                                                  "uchar blue", "uchar class", "float confidence", "int frame",
                                                  "int instance", "uchar future"}));
  const size_t per_frame = scene.dynamic_frames[0].points.size(), record = 29;
  ASSERT_EQ(header.elements[0].count, 4 * per_frame);
  ASSERT_EQ(fs::file_size(dir / "cloud_dynamic.ply"), header.header_bytes + 4 * per_frame * record);
  // The first point of frame 2.
  in.seekg(static_cast<std::streamoff>(header.header_bytes + 2 * per_frame * record));
  char bytes[29];
  in.read(bytes, 29);
  float xyz[3], confidence;
  int32_t frame, instance;
  std::memcpy(xyz, bytes, 12);
  std::memcpy(&confidence, bytes + 16, 4);
  std::memcpy(&frame, bytes + 20, 4);
  std::memcpy(&instance, bytes + 24, 4);
  const PointCloud& points = scene.dynamic_frames[2].points;
  EXPECT_EQ(Eigen::Vector3f(xyz[0], xyz[1], xyz[2]), points.position[0]);
  EXPECT_EQ(static_cast<uint8_t>(bytes[12]), points.color[0][0]);
  EXPECT_EQ(static_cast<uint8_t>(bytes[15]), points.label[0]);
  EXPECT_EQ(confidence, points.confidence[0]);
  EXPECT_EQ(frame, 2);
  EXPECT_EQ(instance, 7);  // the instance's id, not its index
  EXPECT_EQ(bytes[28], 0);  // observed, not future
}

TEST(SplatExportAll, OutputPathThatIsAFileIsANamedError) {
  const fs::path file = test::scratch_dir("export_bad") / "not_a_folder";
  std::ofstream(file) << "x";
  const Scene4D scene = test::small_scene();
  try {
    export_all(scene, init_from_scene(scene), file);
    ADD_FAILURE() << "exported into a file";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": ", 0), 0u) << e.what();
  }
}

TEST(SplatExportAll, FormatListChoosesTheStaticSplatFilesAndNamesAnUnknownOne) {
  ExportOptions options;
  EXPECT_EQ(splat_format_list(options), "ply,splat");  // the defaults of every earlier run
  set_splat_formats(options, "spz,sog,gltf,lod");
  EXPECT_FALSE(options.splat_ply);
  EXPECT_TRUE(options.splat_spz && options.splat_sog && options.splat_gltf && options.splat_lod);
  EXPECT_TRUE(options.glb && options.colmap);  // --format is about the splats only
  try {
    set_splat_formats(options, "ply,ksplat");
    ADD_FAILURE() << "no error for ksplat";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "--format: unknown splat format 'ksplat' (known: ply, splat, spz, sog, gltf, lod)");
  }
  const Scene4D scene = test::small_scene();
  const fs::path dir = test::scratch_dir("export_formats");
  set_splat_formats(options, "spz,sog,gltf,lod");
  std::set<std::string> names;
  for (const ExportedFile& f : export_all(scene, init_from_scene(scene), dir, options)) names.insert(f.path.filename());
  for (const char* name : {"splats_static.spz", "splats_static.sog", "splats_static.glb", "splats_lod"})
    EXPECT_TRUE(names.count(name)) << name;
  EXPECT_FALSE(names.count("splats_static.ply"));
  EXPECT_TRUE(fs::exists(dir / "splats_lod" / "lod-meta.json"));
}

}  // namespace
}  // namespace lfg::splat
