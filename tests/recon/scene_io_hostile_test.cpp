// Hostile scene folders (issue 17): scene.json may only name an arrays file inside its folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "recon/fusion/scene_io.h"
#include "recon/npz.h"
#include "tests/common/test_support.h"

namespace lfg::fusion {
namespace {

using lfg::test::expect_file_error;

// An empty scene written to dir/name, and a second folder "outside" holding a valid scene.npz.
std::filesystem::path scene_with_arrays(const std::string& test, const std::string& arrays) {
  const auto root = test::scratch_dir(test);
  save_scene(Scene4D{}, root / "outside");
  save_scene(Scene4D{}, root / "scene");
  std::ifstream in(root / "scene" / "scene.json");
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = json.find("\"scene.npz\"");
  EXPECT_NE(at, std::string::npos);
  json.replace(at, 11, arrays);
  std::ofstream(root / "scene" / "scene.json") << json;
  return root / "scene";
}

TEST(SceneIoHostile, ArraysOutsideTheFolderAreRefused) {
  // `../outside/scene.npz` and absolute paths were read; /dev/zero was read forever.
  for (const std::string arrays : {"\"../outside/scene.npz\"", "\"/dev/zero\"", "\"./../outside/scene.npz\"", "17"}) {
    SCOPED_TRACE(arrays);
    const auto dir = scene_with_arrays("scene_hostile_arrays", arrays);
    const std::string m = expect_file_error([&] { load_scene(dir); }, (dir / "scene.json").string());
    EXPECT_NE(m.find("'arrays'"), std::string::npos) << m;
  }
}

TEST(SceneIoHostile, ALinkOutOfTheFolderIsRefused) {
  const auto dir = scene_with_arrays("scene_hostile_link", "\"link.npz\"");
  std::filesystem::create_symlink(dir.parent_path() / "outside" / "scene.npz", dir / "link.npz");
  const std::string m = expect_file_error([&] { load_scene(dir); }, (dir / "scene.json").string());
  EXPECT_NE(m.find("out of the scene folder"), std::string::npos) << m;
}

TEST(SceneIoHostile, ArraysInsideTheFolderStillLoad) {
  const auto dir = scene_with_arrays("scene_hostile_inside", "\"scene.npz\"");
  EXPECT_NO_THROW(load_scene(dir));
}

}  // namespace
}  // namespace lfg::fusion

namespace lfg::fusion {
namespace {

TEST(SceneIoHostile, IntegersThatAreNotIntsAreRefused) {
  // nlohmann converts 2e38 to int with undefined behaviour (the fuzzer's finding in the training config).
  const auto dir = test::scratch_dir("scene_hostile_int") / "scene";
  Scene4D scene;
  scene.windows.emplace_back();
  save_scene(scene, dir);
  std::ifstream in(dir / "scene.json");
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = json.find("\"window\": 0");
  ASSERT_NE(at, std::string::npos) << json;
  json.replace(at, 11, "\"window\": 2e38");
  std::ofstream(dir / "scene.json") << json;
  const std::string m = test::expect_file_error([&] { load_scene(dir); }, (dir / "scene.json").string());
  EXPECT_NE(m.find("not a whole number"), std::string::npos) << m;
}

}  // namespace
}  // namespace lfg::fusion

namespace lfg::fusion {
namespace {

// The sky map's array is optional, but one that is there must be an RGBA image of a sane size.
TEST(SceneIoHostile, AMalformedSkyMapIsRefusedNamingTheArrays) {
  const auto dir = test::scratch_dir("scene_hostile_sky") / "scene";
  Scene4D scene;
  scene.sky = cv::Mat(4, 8, CV_8UC4, cv::Scalar(10, 20, 30, 255));
  save_scene(scene, dir);
  ASSERT_EQ(load_scene(dir).sky.size(), scene.sky.size());
  const NpzArchive good = read_npz(dir / "scene.npz");
  for (const std::vector<int64_t>& shape : std::vector<std::vector<int64_t>>{{4, 8, 3}, {32, 8}, {9000, 1, 4}}) {
    SCOPED_TRACE(shape.size());
    NpzWriter npz;
    for (const auto& [name, array] : good)
      if (name != "sky_rgba") npz.add(name, array);
    int64_t count = 1;
    for (int64_t d : shape) count *= d;
    npz.add<uint8_t>("sky_rgba", shape, std::vector<uint8_t>(static_cast<size_t>(count), 7));
    npz.write(dir / "scene.npz");
    const std::string m = expect_file_error([&] { load_scene(dir); }, (dir / "scene.npz").string());
    EXPECT_NE(m.find("sky_rgba"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace lfg::fusion
