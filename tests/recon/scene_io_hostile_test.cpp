// Hostile scene folders (issue 17): scene.json may only name an arrays file inside its folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "recon/fusion/scene_io.h"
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
