// `lfg4d teach` end to end: the fixtures' pi3-tiny as the teacher, a segmenter scripted here (road
// below the middle row, sky above, at half resolution so the resize path runs), a synthetic clip;
// the files it writes must be what `lfg4d train` reads. (That the motion labels find the moving
// objects is tests/recon/teach_motion_labels_test.cpp, with exact teacher geometry: pi3-tiny's
// random weights give none.)
#include <gtest/gtest.h>
#include <torch/script.h>

#include <fstream>
#include <limits>
#include <tuple>
#include <nlohmann/json.hpp>

#include "recon/error.h"
#include "recon/model/segmenter.h"
#include "recon/prediction_io.h"
#include "recon/semantics.h"
#include "recon/teach/teacher_files.h"
#include "tests/common/test_support.h"

namespace lfg {
namespace {
namespace fs = std::filesystem;

constexpr int kRoad = 0, kSky = 5;

fs::path scripted_segmenter(const fs::path& dir, const std::string& body) {
  torch::jit::Module m("RowSegmenter");
  m.define(body);
  const fs::path path = dir / "segmenter.pt";
  m.save(path.string());
  return path;
}

const char* kRowSegmenter = R"JIT(
def forward(self, x):
    h = x.size(2)
    w = x.size(3)
    rows = torch.arange(h).view(1, 1, h, 1).expand(1, 1, h, w).to(x.dtype)
    road = (rows >= h / 2).to(x.dtype) * 20.0
    sky = 20.0 - road
    zero = torch.zeros_like(road)
    return torch.cat([road, zero, zero, zero, zero, sky, zero], 1)[:, :, ::2, ::2]
)JIT";

TEST(Segmenter, RunsAScriptedModuleAndResizesItsLogits) {
  const fs::path dir = test::scratch_dir("segmenter");
  Segmenter s = Segmenter::load(scripted_segmenter(dir, kRowSegmenter));
  const int w = 8, h = 6;
  const std::vector<float> p = s.probabilities(cv::Mat(h, w, CV_8UC3, cv::Scalar::all(128)), w, h);
  ASSERT_EQ(p.size(), size_t(w * h * kNumClasses));
  EXPECT_GT(p[(0 * w + 3) * kNumClasses + kSky], 0.99f);   // top row
  EXPECT_GT(p[(5 * w + 3) * kNumClasses + kRoad], 0.99f);  // bottom row
  float sum = 0;
  for (int c = 0; c < kNumClasses; ++c) sum += p[(2 * w + 1) * kNumClasses + c];
  EXPECT_NEAR(sum, 1.0f, 1e-5f);
}

TEST(Segmenter, RefusesWhatIsNotASegmenterNamingTheFile) {
  const fs::path dir = test::scratch_dir("segmenter-bad");
  const fs::path junk = dir / "junk.pt";
  std::ofstream(junk) << "not a TorchScript archive";
  test::expect_file_error([&] { Segmenter::load(junk); }, junk.string());
  const fs::path three = scripted_segmenter(dir, "def forward(self, x):\n    return x\n");  // 3 channels, not 7
  Segmenter s = Segmenter::load(three);
  const std::string message =
      test::expect_file_error([&] { s.probabilities(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(0)), 4, 4); }, three.string());
  EXPECT_NE(message.find("expected [1, 7, h, w]"), std::string::npos) << message;
}

// Issue 32: a failing script printed its 56-line TorchScript traceback naming no file, a [1,7,0,0]
// output a LibTorch stack, and NaN logits went into the teacher files unremarked.
TEST(Segmenter, AFailingScriptAnEmptyOutputOrNaNIsOneLineNamingTheFile) {
  const fs::path dir = test::scratch_dir("segmenter-hostile");
  const cv::Mat frame(8, 16, CV_8UC3, cv::Scalar::all(100));
  for (const auto& [name, body, expected] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"raises", "def forward(self, x):\n    assert x.size(2) < 0, 'my segmenter broke'\n    return x\n",
            "my segmenter broke"},
           {"empty", "def forward(self, x):\n    return torch.zeros(1, 7, 0, 0)\n", "[1, 7, 0, 0]"},
           {"nan", "def forward(self, x):\n    return torch.full([1, 7, 4, 8], float('nan'))\n", "NaN or infinite logits"},
           {"inf", "def forward(self, x):\n    return torch.full([1, 7, 4, 8], float('inf'))\n", "NaN or infinite logits"}}) {
    SCOPED_TRACE(name);
    const fs::path sub = dir / name;
    fs::create_directories(sub);
    const fs::path path = scripted_segmenter(sub, body);
    Segmenter s = Segmenter::load(path);
    const std::string m = test::expect_file_error([&] { s.probabilities(frame, 16, 8); }, path.string());
    EXPECT_NE(m.find(expected), std::string::npos) << m;
    EXPECT_EQ(m.find("Traceback"), std::string::npos) << m;
  }
}

// The teacher files are checked when written too: NaN from the teacher model itself never reaches one.
TEST(TeacherFiles, ANaNTeacherValueIsRefusedNamingTheFileAndFrame) {
  Prediction teacher;
  teacher.width = 4;
  teacher.height = 2;
  teacher.observed = 2;
  for (int i = 0; i < 2; ++i) {
    PredictedFrame f;
    f.local_points.assign(4 * 2 * 3, 1.0f);
    f.world_points = f.local_points;
    f.confidence.assign(4 * 2, 0.5f);
    f.image.assign(4 * 2 * 3, 0);
    teacher.frames.push_back(f);
  }
  teacher.frames[1].confidence[3] = std::numeric_limits<float>::quiet_NaN();
  const fs::path file = test::scratch_dir("teacher-nan-write") / "w.npz";
  const std::string m =
      test::expect_file_error([&] { teach::write_teacher_window(teacher, 0, {}, file); }, file.string());
  EXPECT_NE(m.find("frame 1 has NaN or infinite confidence"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(file));
}

TEST(TeachCli, WritesTeacherFilesThatTrainReads) {
  const fs::path pi3 = test::shared_dir() / "fixtures/pi3-tiny/model.safetensors";
  LFG_REQUIRE_FILE(pi3);
  const fs::path dir = test::scratch_dir("teach-cli");
  const std::string bin = test::lfg4d_binary().string();
  std::string out;
  ASSERT_EQ(test::run_command(bin + " synth --seed 4 --frames 11 --frame-size 112x56 --out " + (dir / "clip").string(), &out), 0) << out;
  const fs::path seg = scripted_segmenter(dir, kRowSegmenter);
  const fs::path teachers = dir / "teachers";
  ASSERT_EQ(test::run_command(bin + " teach " + (dir / "clip/clip.mp4").string() + " --model " + pi3.string() +
                                  " --size 112x56 --threads 1 --hz 0 --seg-model " + seg.string() + " --out " +
                                  teachers.string(),
                              &out),
            0)
      << out;
  // 11 frames in windows of 3 + 3 with one frame of overlap: windows start at 0 and 5.
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(teachers / "teach.json"));
  ASSERT_EQ(manifest["clips"].size(), 1u);
  ASSERT_EQ(manifest["clips"][0]["windows"].size(), 2u) << manifest.dump();
  for (const char* name : {"clip-w0000.npz", "clip-w0001.npz"}) {
    const Prediction p = load_prediction(teachers / name);
    ASSERT_EQ(p.frames.size(), 6u) << name;
    EXPECT_EQ(p.width, 112);
    EXPECT_EQ(p.height, 56);
    for (const PredictedFrame& f : p.frames) {
      EXPECT_EQ(f.window, 0);
      ASSERT_EQ(f.semantics.size(), 112u * 56u * kNumClasses);
      EXPECT_EQ(f.label(0), kSky);                 // top-left pixel: the segmenter's sky
      EXPECT_EQ(f.label(112 * 55 + 50), kRoad);     // bottom row: its road
      ASSERT_EQ(f.motion.size(), 112u * 56u);
      for (float m : f.motion) ASSERT_TRUE(m == 0.0f || m == 1.0f);
      EXPECT_EQ(f.image.size(), 112u * 56u * 3u);
    }
  }
  for (const auto& e : fs::directory_iterator(teachers))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "left behind: " << e.path();
  EXPECT_FALSE(fs::exists(teachers / ".cache")) << "the resume cache outlived a finished run";

  // Two steps of `lfg4d train` on them, one file held out for validation.
  const fs::path config = dir / "teach-train.json";
  std::ofstream(config) << R"({
    "model": {"patch_size": 14, "enc_img_size": 56, "enc_embed_dim": 32, "enc_depth": 1, "enc_num_heads": 2,
              "dec_embed_dim": 32, "dec_depth": 2, "dec_num_heads": 2, "head_dec_embed_dim": 32, "head_dec_depth": 1,
              "head_dec_num_heads": 2, "point_dec_out_dim": 32, "camera_dec_out_dim": 16,
              "ar_n_layers": 1, "ar_n_heads": 2, "ar_d_ff": 96, "ar_max_seq_len": 8, "ar_max_spatial_len": 64,
              "segmentation_num_classes": 7, "motion_channels": 1},
    "input_width": 56, "input_height": 28, "observed": 3, "future": 3, "batch": 1,
    "stages": [{"name": "all", "steps": 2}], "threads": 1, "checkpoint_every": 2, "validation_every": 2,
    "data": {"source": "teacher_files", "teacher_dir": ")" + teachers.string() + R"(", "validation_files": 1}})";
  ASSERT_EQ(test::run_command(bin + " train -q --config " + config.string() + " --out " + (dir / "student.safetensors").string(), &out), 0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "student.safetensors"));
}

// Issue 29: without --seg-model the street teacher (ESPNetv2 on Cityscapes, bundled) gives every frame its
// semantics natively; pi3 has no semantic head, so the classes can only be the teacher's, and they agree
// with the synthetic street's truth for most pixels (a teacher of real streets on rendered ones).
TEST(TeachCli, TheStreetTeacherGivesTheSemanticsWithoutTorchScript) {
  const fs::path pi3 = test::shared_dir() / "fixtures/pi3-tiny/model.safetensors";
  LFG_REQUIRE_FILE(pi3);
  const fs::path dir = test::scratch_dir("teach-street");
  const std::string bin = test::lfg4d_binary().string();
  std::string out;
  ASSERT_EQ(test::run_command(bin + " synth --seed 4 --frames 6 --frame-size 224x126 --out " + (dir / "clip").string(), &out), 0) << out;
  const fs::path teachers = dir / "teachers";
  ASSERT_EQ(test::run_command(bin + " teach " + (dir / "clip/clip.mp4").string() + " --model " + pi3.string() +
                                  " --size 224x126 --threads 1 --hz 0 --out " + teachers.string(),
                              &out),
            0)
      << out;
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(teachers / "teach.json"));
  EXPECT_EQ(manifest["semantics"], "teacher");
  const Prediction p = load_prediction(teachers / "clip-w0000.npz");
  const Prediction gt = load_prediction(dir / "clip" / "gt.npz");
  ASSERT_EQ(p.frames.size(), 6u);
  size_t agree = 0, pixels = 0;
  for (const PredictedFrame& f : p.frames) {
    ASSERT_EQ(f.semantics.size(), 224u * 126u * kNumClasses);
    const PredictedFrame& truth = gt.frames.at(static_cast<size_t>(f.frame_index));
    for (size_t i = 0; i < p.pixels(); i += 7, ++pixels) agree += f.label(i) == truth.label(i);
  }
  const double accuracy = static_cast<double>(agree) / pixels;
  std::printf("[ teach, street teacher ] pixel accuracy against the synthetic truth %.3f\n", accuracy);
  EXPECT_GT(accuracy, 0.6);
}

// Issue 32: a refusal after --out was created (here: a clip too short for the teacher's window) left an
// empty --out folder behind.
TEST(TeachCli, ARefusalBeforeAnyFileLeavesNoOutFolder) {
  const fs::path pi3 = test::shared_dir() / "fixtures/pi3-tiny/model.safetensors";
  LFG_REQUIRE_FILE(pi3);
  const fs::path dir = test::scratch_dir("teach-refused");
  const std::string bin = test::lfg4d_binary().string();
  std::string out;
  ASSERT_EQ(test::run_command(bin + " synth --seed 4 --frames 4 --frame-size 112x56 --out " + (dir / "clip").string(), &out), 0) << out;
  const fs::path teachers = dir / "teachers" / "run1";
  EXPECT_EQ(test::run_command(bin + " teach " + (dir / "clip/clip.mp4").string() + " --model " + pi3.string() +
                                  " --size 112x56 --threads 1 --hz 0 --out " + teachers.string(),
                              &out),
            1)
      << out;
  EXPECT_NE(out.find("a teacher window needs 6"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(teachers)) << "left behind";
  EXPECT_TRUE(test::no_library_lines(out));
}

}  // namespace
}  // namespace lfg
