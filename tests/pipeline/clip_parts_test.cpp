// A long clip in parts (pipeline/clip_parts.h), on a synthetic clip with a model that answers with the
// ground truth: the parts hold their own frames, share one window's with the part before, and land in
// one world, where the whole clip as one scene puts every camera.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "pipeline/clip_parts.h"
#include "recon/fusion/move_scene.h"
#include "recon/fusion/scene_io.h"
#include "recon/fusion/sky_map.h"
#include "tests/pipeline/synthetic_run.h"

namespace lfg::pipeline {
namespace {

// Camera centres of a TUM trajectory file, by time.
std::vector<std::pair<double, Eigen::Vector3d>> tum_centres(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::pair<double, Eigen::Vector3d>> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double t, x, y, z;
    fields >> t >> x >> y >> z;
    out.push_back({t, {x, y, z}});
  }
  return out;
}

Options written_to(const SyntheticClip& clip, const fs::path& out) {
  fs::create_directories(out);
  Options o = clip.options();
  o.scene_dir = out;
  o.prediction_file = out / "prediction.npz";
  o.predict.cache_dir = out / "prediction.cache";
  o.remove_cache_when_done = true;
  o.fuse.camera_height = 1.55;  // the synthetic camera's: both runs in metres by the same rule
  // The poses' travel: the road's is measured on each part's own windows (on 112x64 frames a few
  // windows' flow is too coarse to agree with the whole clip's); this test is of the joints.
  o.travel = Travel::Poses;
  return o;
}

TEST(ClipParts, APartsRunPutsEveryCameraWhereTheWholeClipAsOneSceneDoes) {
  SyntheticClip clip("clip_parts", 30);
  GroundTruthModel model(clip.synth.gt);
  const Options whole = written_to(clip, clip.dir / "whole");
  const ClipRun one = run_clip_in_parts(clip.frames, whole, PartsOptions{0}, given(model));
  EXPECT_FALSE(one.in_parts);
  EXPECT_TRUE(fs::exists(whole.scene_dir / "scene.json"));

  const Options cut = written_to(clip, clip.dir / "parts");
  std::vector<int> seen;
  const ClipRun parts = run_clip_in_parts(clip.frames, cut, PartsOptions{12}, given(model), {},
                                          [&](int part, const Result& r) {
                                            seen.push_back(part);
                                            EXPECT_LE(r.clip.size(), 12u) << "a part holds its own frames only";
                                          });
  ASSERT_TRUE(parts.in_parts);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(parts.frames, 30);
  EXPECT_FALSE(fs::exists(cut.scene_dir / "scene.json"));
  const PartsIndex index = load_parts_index(cut.scene_dir);
  ASSERT_EQ(index.parts.size(), 3u);
  EXPECT_EQ(index.shared_frames, 3);
  // 0..11, then 9..20 (sharing 9, 10, 11), then 18..29.
  EXPECT_EQ(index.parts[1].first_tick, 9);
  EXPECT_EQ(index.parts[2].first_tick, 18);
  EXPECT_EQ(index.parts[2].ticks, 12);
  EXPECT_EQ(index.part_at(index.parts[1].start() - 0.01), 0);
  EXPECT_EQ(index.part_at(index.parts[1].start()), 1);
  EXPECT_EQ(index.part_at(100.0), 2);
  EXPECT_EQ(index.metres_per_unit, 1.0);
  for (const ClipPart& p : index.parts) {
    const Scene4D scene = fusion::load_scene(cut.scene_dir / p.dir);
    EXPECT_EQ(scene.cameras.front().frame_index, p.frame_index.front()) << p.dir;
    EXPECT_TRUE(fs::exists(cut.scene_dir / p.dir / "splats_static.ply")) << p.dir;
    EXPECT_TRUE(fs::exists(cut.scene_dir / p.dir / "prediction.npz")) << p.dir;
    EXPECT_FALSE(fs::exists(cut.scene_dir / p.dir / "prediction.cache")) << p.dir;
  }

  // The whole clip's trajectory: a camera per frame, each where the one scene has it (exactly, with the
  // truth's poses: a joint adds no step).
  const auto a = tum_centres(whole.scene_dir / "trajectory_observed.txt");
  const auto b = tum_centres(cut.scene_dir / "trajectory_observed.txt");
  ASSERT_EQ(a.size(), 30u);
  ASSERT_EQ(b.size(), 30u);
  double path = 0, worst = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k].first, b[k].first, 1e-6);
    worst = std::max(worst, (a[k].second - b[k].second).norm());
    if (k > 0) path += (a[k].second - a[k - 1].second).norm();
  }
  EXPECT_GT(path, 10.0);
  EXPECT_LT(worst, 0.01 * path) << "worst camera " << worst << " m off the one scene's, over a " << path << " m path";

  // What `eval --scene` scores: each pose of the whole path with its frame.
  const std::vector<metrics::TrajectoryFrame> scored = parts_trajectory(cut.scene_dir);
  ASSERT_EQ(scored.size(), 30u);
  for (int k = 0; k < 30; ++k) {
    EXPECT_EQ(scored[k].frame_index, k);
    EXPECT_LT((scored[k].cam_to_world.topRightCorner<3, 1>() - b[k].second).norm(), 1e-5);
  }
}

TEST(ClipParts, AClipThatFitsInOnePartIsOneSceneAsBefore) {
  SyntheticClip clip("clip_parts_one", 12);
  GroundTruthModel model(clip.synth.gt);
  const Options o = written_to(clip, clip.dir / "out");
  std::vector<int> seen;
  const ClipRun run = run_clip_in_parts(clip.frames, o, PartsOptions{12}, given(model), {},
                                        [&](int part, const Result&) { seen.push_back(part); });
  EXPECT_FALSE(run.in_parts);
  EXPECT_EQ(seen, std::vector<int>{-1});
  EXPECT_TRUE(fs::exists(o.scene_dir / "scene.json"));
  EXPECT_FALSE(fs::exists(o.scene_dir / kPartsIndexFile));
}

TEST(ClipParts, TheLastPartTakesATailShorterThanAQuarterPart) {
  SyntheticClip clip("clip_parts_tail", 30);
  GroundTruthModel model(clip.synth.gt);
  const Options o = written_to(clip, clip.dir / "out");
  // Parts of 16: 0..15, then 13..29 (17 frames, within the last part's allowance of 20) rather than a
  // third part of the 4 frames after 13..28.
  const ClipRun run = run_clip_in_parts(clip.frames, o, PartsOptions{16}, given(model));
  ASSERT_TRUE(run.in_parts);
  ASSERT_EQ(run.index.parts.size(), 2u);
  EXPECT_EQ(run.index.parts[1].first_tick, 13);
  EXPECT_EQ(run.index.parts[1].ticks, 17);
  EXPECT_EQ(run.frames, 30);
}

TEST(ClipParts, ARerunOfTheSameRunKeepsThePartsWrittenAndGoesOnFromTheNext) {
  SyntheticClip clip("clip_parts_resume", 30);
  const Options o = written_to(clip, clip.dir / "out");
  PartsOptions parts{12, "run A"};
  GroundTruthModel first(clip.synth.gt);
  run_clip_in_parts(clip.frames, o, parts, given(first));
  EXPECT_EQ(first.runs, 3);
  const auto whole = tum_centres(o.scene_dir / "trajectory_observed.txt");

  // Killed after part 1: part 2 is gone, the index lists parts 0 and 1.
  PartsIndex index = load_parts_index(o.scene_dir);
  fs::remove_all(o.scene_dir / index.parts[2].dir);
  index.parts.pop_back();
  save_parts_index(index, o.scene_dir);
  GroundTruthModel again(clip.synth.gt);
  const ClipRun resumed = run_clip_in_parts(clip.frames, o, parts, given(again));
  EXPECT_EQ(again.runs, 1) << "only part 2 runs";
  EXPECT_EQ(resumed.frames, 30);
  EXPECT_EQ(load_parts_index(o.scene_dir).parts.size(), 3u);
  const auto after = tum_centres(o.scene_dir / "trajectory_observed.txt");
  ASSERT_EQ(after.size(), whole.size());
  for (size_t k = 0; k < whole.size(); ++k) EXPECT_LT((after[k].second - whole[k].second).norm(), 1e-4) << "frame " << k;

  GroundTruthModel done(clip.synth.gt);
  run_clip_in_parts(clip.frames, o, parts, given(done));
  EXPECT_EQ(done.runs, 0) << "a whole run is kept whole";
  GroundTruthModel other(clip.synth.gt);
  run_clip_in_parts(clip.frames, o, PartsOptions{12, "run B"}, given(other));
  EXPECT_EQ(other.runs, 3) << "another run's parts are not this run's";
}

TEST(ClipParts, AMalformedIndexIsRefusedNamingItsFile) {
  const fs::path dir = test::scratch_dir("clip_parts_index");
  auto refused = [&](const std::string& text, const std::string& what) {
    std::ofstream(dir / kPartsIndexFile) << text;
    const std::string message = test::expect_file_error([&] { load_parts_index(dir); }, (dir / kPartsIndexFile).string());
    EXPECT_NE(message.find(what), std::string::npos) << message;
  };
  const std::string head = R"({"format":"lfg4d-parts","part_frames":4,"shared_frames":3,"parts":[)";
  refused("{}", "not an lfg4d parts index");
  refused(head + "]}", "lists no parts");
  refused(head + R"({"dir":"../elsewhere","first_tick":0,"ticks":1,"times":[0],"frame_index":[0]}]})", "not a folder name");
  refused(head + R"({"dir":"part-000","first_tick":0,"ticks":2,"times":[0],"frame_index":[0]}]})", "its 2 frames");
  refused(head + R"({"dir":"part-000","first_tick":0,"ticks":2,"times":[1,0],"frame_index":[0,1]}]})", "do not increase");
}

TEST(MoveScene, EveryPoseAndPointMovesRigidlyAndTheSkyKeepsItsWorldDirections) {
  Scene4D scene;
  scene.static_cloud.push_back({1, 2, 3}, {10, 20, 30}, 0, 1);
  SceneCamera camera;
  scene.cameras.push_back(camera);
  DynamicInstance car;
  car.object_to_world.push_back(Eigen::Matrix4f::Identity());
  car.points.push_back({0.5f, 0, 0}, {1, 1, 1}, 1, 1);
  scene.instances.push_back(car);
  // A sky lit in one direction only: straight ahead of the first camera (+z), level.
  scene.sky = cv::Mat::zeros(64, 128, CV_8UC4);
  const Eigen::Vector2d ahead = fusion::sky_texel({0, 0, 1}, 128, 64);
  cv::circle(scene.sky, cv::Point(static_cast<int>(ahead.x()), static_cast<int>(ahead.y())), 3, cv::Scalar(255, 0, 0, 255), -1);

  Eigen::Matrix4f move = Eigen::Matrix4f::Identity();
  move.topLeftCorner<3, 3>() = Eigen::AngleAxisf(static_cast<float>(M_PI / 2), Eigen::Vector3f::UnitY()).toRotationMatrix();
  move.topRightCorner<3, 1>() = Eigen::Vector3f(5, 0, -1);
  fusion::move_scene(scene, move);
  const Eigen::Vector3f point = move.topLeftCorner<3, 3>() * Eigen::Vector3f(1, 2, 3) + Eigen::Vector3f(5, 0, -1);
  EXPECT_LT((scene.static_cloud.position[0] - point).norm(), 1e-5);
  EXPECT_LT((scene.cameras[0].cam_to_world - move).norm(), 1e-6);
  EXPECT_LT((scene.instances[0].object_to_world[0] - move).norm(), 1e-6);
  EXPECT_EQ(scene.instances[0].points.position[0], Eigen::Vector3f(0.5f, 0, 0)) << "an object's points are in its own frame";
  // +z turned a quarter about y is +x: the lit texel is there now, and no longer ahead.
  const Eigen::Vector2d right = fusion::sky_texel({1, 0, 0}, 128, 64);
  EXPECT_GT(scene.sky.at<cv::Vec4b>(static_cast<int>(right.y()), static_cast<int>(right.x()))[3], 200);
  EXPECT_EQ(scene.sky.at<cv::Vec4b>(static_cast<int>(ahead.y()), static_cast<int>(ahead.x()))[3], 0);
}

}  // namespace
}  // namespace lfg::pipeline
