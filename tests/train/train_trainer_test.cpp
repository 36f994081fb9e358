// The training loop on a CI-sized student: a few steps on a fixed batch lower every loss, and a
// resumed run takes exactly the steps of an uninterrupted one.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "recon/error.h"
#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "recon/train/samples.h"
#include "recon/train/trainer.h"
#include "tests/common/test_support.h"
#include "tests/train/tiny_train_config.h"

namespace lfg::train {
namespace {

std::string tiny_config(const std::string& extra,
                        const std::string& data = R"("validation_clips": 1, "max_start_frame": 5)") {
  return tiny_train_config(extra, data);
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(TrainTrainer, StepsOnAFixedBatchLowerEveryLoss) {
  const TrainConfig config = parse_train_config(
      tiny_config(R"(, "stages": [{"name": "all", "steps": 40}], "augment": {"enabled": false},
                     "optimizer": {"lr": 0.003, "warmup_steps": 0})"),
      "tiny");
  TrainOptions options;
  options.out = test::scratch_dir("fixed-batch") / "w.safetensors";
  options.progress = false;
  Trainer trainer(config, options);
  const std::vector<TrainSample> batch{make_sample_source(config)->train_sample(0, 0)};
  const StepLosses before = trainer.evaluate(batch);
  for (int i = 0; i < 40; ++i) trainer.train_step(batch);
  const StepLosses after = trainer.evaluate(batch);
  EXPECT_LT(after.total, before.total);
  for (size_t i = 0; i < before.terms.size(); ++i) {
    const std::string& name = Trainer::term_names()[i];
    if (name == "photometric" || name == "rays" || name == "road") {  // real frames only: zero on a synthetic batch
      EXPECT_EQ(before.terms[i], 0);
      continue;
    }
    EXPECT_GT(before.terms[i], 0) << name;
    EXPECT_LT(after.terms[i], before.terms[i]) << name;
  }
}

// A fixed batch of real data lowers the terms that data has, and only those: CamVid's partial-label
// segmentation, the real clip's photometric loss, and on both the pinhole rays.
TEST(TrainTrainer, StepsOnAFixedRealBatchLowerItsLosses) {
  const auto camvid = test::shared_dir() / "data" / "camvid";
  const auto video = test::shared_dir() / "clips" / "highway-solid-white-right.mp4";
  LFG_REQUIRE_FILE(camvid);
  LFG_REQUIRE_FILE(video);
  const std::string data = R"("validation_clips": 0, "camvid_dir": ")" + camvid.string() + R"(", "videos": [")" +
                           video.string() + R"("], "video_max_stride": 8, "mix": {"base": 1, "camvid": 1, "video": 1})";
  const TrainConfig config = parse_train_config(
      tiny_config(R"(, "stages": [{"name": "all", "steps": 200}], "augment": {"enabled": false},
                     "optimizer": {"lr": 0.003, "warmup_steps": 0}, "losses": {"rays": 0.5, "road_geometry": 0.5})",
                  data),
      "tiny");
  TrainOptions options;
  options.out = test::scratch_dir("fixed-real-batch") / "w.safetensors";
  options.progress = false;
  Trainer trainer(config, options);
  const auto source = make_sample_source(config);
  // The first step whose batch is of a kind (the mix draws one source per step).
  auto batch_of = [&](const std::string& kind) {
    std::vector<TrainSample> batch;
    for (int step = 0; batch.empty() && step < 100; ++step) {
      TrainSample s = source->train_sample(step, 0);
      const std::string k = s.photometric ? "photometric" : s.allowed.empty() ? "synthetic" : "segmentation";
      if (k == kind) batch.push_back(std::move(s));
    }
    return batch;
  };
  // A random student's cameras explain no real motion: every pixel is better explained by the
  // un-warped neighbour, so auto-masking leaves the photometric loss nothing to learn from (as
  // Monodepth2 starts its pose net near zero motion). A few synthetic steps give it cameras first.
  const std::vector<TrainSample> synthetic = batch_of("synthetic");
  ASSERT_FALSE(synthetic.empty());
  for (int i = 0; i < 30; ++i) trainer.train_step(synthetic);
  // CamVid's labels teach semantics and, where a label cannot move, motion, and their road and cars
  // the road geometry; video (here without a teacher, so without classes) teaches photometry; neither
  // has a geometry teacher, so both keep the rays a pinhole.
  const std::map<std::string, std::set<std::string>> taught{{"segmentation", {"segmentation", "motion", "rays", "road"}},
                                                            {"photometric", {"photometric", "rays"}}};
  for (const auto& [kind, terms] : taught) {
    const std::vector<TrainSample> batch = batch_of(kind);
    ASSERT_FALSE(batch.empty()) << kind;
    const StepLosses before = trainer.evaluate(batch);
    for (int i = 0; i < 60; ++i) trainer.train_step(batch);
    const StepLosses after = trainer.evaluate(batch);
    for (size_t i = 0; i < before.terms.size(); ++i) {
      const std::string& name = Trainer::term_names()[i];
      if (terms.count(name)) {
        EXPECT_GT(before.terms[i], 0) << name;
        EXPECT_LT(after.terms[i], 0.95 * before.terms[i]) << name;
      } else {
        EXPECT_EQ(before.terms[i], 0) << kind << " batch has no " << name << " target";
      }
    }
  }
}

TEST(TrainTrainer, ResumingGivesTheSameStepsAsAnUninterruptedRun) {
  const TrainConfig config =
      parse_train_config(tiny_config(R"(, "stages": [{"name": "geometry", "steps": 2}, {"name": "all", "steps": 2}],
                                        "checkpoint_every": 100, "validation_every": 3)"),
                         "tiny");
  const auto dir = test::scratch_dir("resume");
  TrainOptions whole;
  whole.out = dir / "whole.safetensors";
  whole.progress = false;
  Trainer(config, whole).run();

  TrainOptions part = whole;
  part.out = dir / "part.safetensors";
  part.stop_after = 2;
  {
    Trainer first(config, part);
    first.run();
    EXPECT_EQ(first.step(), 2);
  }
  part.stop_after = 0;
  part.resume = true;
  // What a run killed while it wrote its random start leaves (the suite's SIGKILL test once caught one,
  // under the final-looking name it then had): the resumed run removes it.
  const auto leftover = dir / "part.safetensors.train" / "random-init-0.safetensors.tmp";
  std::ofstream(leftover) << "a killed run's random start";
  Trainer second(config, part);
  EXPECT_FALSE(std::filesystem::exists(leftover));
  EXPECT_EQ(second.step(), 2);
  second.run();
  EXPECT_EQ(second.step(), 4);
  const std::string a = read_file(whole.out), b = read_file(part.out);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the resumed run's weights differ from the uninterrupted run's";

  // The loss logs agree on every step's losses (not on the wall time column).
  auto losses = [](const std::filesystem::path& csv) {
    std::ifstream in(csv);
    std::vector<std::string> rows;
    for (std::string line; std::getline(in, line);) rows.push_back(line.substr(0, line.rfind(',')));
    return rows;
  };
  const auto la = losses(dir / "whole.safetensors.train" / "losses.csv");
  const auto lb = losses(dir / "part.safetensors.train" / "losses.csv");
  EXPECT_EQ(la.size(), 1u + 4u + 2u);  // header, 4 train rows, validation at step 3 and at the end
  EXPECT_EQ(la, lb);
  EXPECT_TRUE(std::filesystem::exists(dir / "part.safetensors.train" / "losses.png"));
}

TEST(TrainTrainer, SyntheticClipsAreDrawnAtTwoFiveAndTenHertz) {
  const TrainConfig config = parse_train_config(tiny_config(""), "tiny");
  const auto source = make_sample_source(config);
  std::set<long> rates;
  for (int step = 0; step < 12; ++step) {
    const TrainSample s = source->train_sample(step, 0);
    ASSERT_EQ(s.teacher.size(), 3u);
    ASSERT_EQ(s.student.size(), 2u);
    rates.insert(std::lround(1.0 / (s.teacher[1].time - s.teacher[0].time)));
    EXPECT_NEAR(s.teacher[2].time - s.teacher[1].time, s.teacher[1].time - s.teacher[0].time, 1e-9);
  }
  EXPECT_EQ(rates, (std::set<long>{2, 5, 10}));
  // Fresh data each step, the same data for the same step.
  EXPECT_NE(source->train_sample(0, 0).description, source->train_sample(1, 0).description);
  EXPECT_EQ(source->train_sample(3, 0).description, source->train_sample(3, 0).description);
  EXPECT_EQ(source->validation_sample(0).description.find("seed 1000000"), 10u);
}

// Teacher files as `lfg4d predict` writes them, standing in for pi3 on all N + M frames: synthetic
// ground truth at 84x63 (not the student's 56x42, so the resize path runs), one clip per file.
std::filesystem::path write_teacher_folder(const std::string& name, int files, int frames) {
  const auto dir = test::scratch_dir(name);
  for (int i = 0; i < files; ++i) {
    SynthOptions o;
    o.seed = 300 + i;
    o.frames = frames;
    o.width = 84;
    o.height = 63;
    o.threads = 1;
    save_prediction(render_synthetic_clip(o).gt, dir / ("teacher" + std::to_string(i) + ".npz"));
  }
  return dir;
}

TEST(TrainTrainer, TeacherFilesGiveResizedSamplesThatTrain) {
  const auto dir = write_teacher_folder("teachers", 3, 4);
  const TrainConfig config = parse_train_config(
      tiny_config(R"(, "stages": [{"name": "all", "steps": 20}], "augment": {"enabled": false},
                     "optimizer": {"lr": 0.003, "warmup_steps": 0})",
                  R"("source": "teacher_files", "validation_files": 1, "teacher_dir": ")" + dir.string() + "\""),
      "tiny");
  const auto source = make_sample_source(config);
  EXPECT_EQ(source->validation_count(), 1);
  EXPECT_EQ(source->validation_sample(0).description, "teacher2.npz");  // the last file is held out
  const TrainSample s = source->train_sample(0, 0);
  ASSERT_EQ(s.teacher.size(), 3u);  // 2 observed + 1 future of the file's 4 frames
  ASSERT_EQ(s.student.size(), 2u);
  EXPECT_EQ(s.student[0].cols, 56);
  EXPECT_EQ(s.student[0].rows, 42);
  for (const PredictedFrame& f : s.teacher) {
    EXPECT_EQ(f.local_points.size(), 56u * 42u * 3u);
    EXPECT_EQ(f.semantics.size(), 56u * 42u * kNumClasses);
    EXPECT_EQ(f.motion.size(), 56u * 42u);
  }
  // The teacher's geometry is the file's, resized by nearest neighbour: the centre pixel's point
  // is one of the file's points (the synthetic world's local points are exact).
  const Prediction file = load_prediction(dir / s.description);
  const float z = s.teacher[0].local_points[(21 * 56 + 28) * 3 + 2];
  bool found = false;
  for (size_t px = 0; px < file.frames[0].confidence.size() && !found; ++px)
    found = file.frames[0].local_points[px * 3 + 2] == z;
  EXPECT_TRUE(found);

  TrainOptions options;
  options.out = test::scratch_dir("teacher-train") / "w.safetensors";
  options.progress = false;
  Trainer trainer(config, options);
  const std::vector<TrainSample> batch{s};
  const StepLosses before = trainer.evaluate(batch);
  for (int i = 0; i < 20; ++i) trainer.train_step(batch);
  EXPECT_LT(trainer.evaluate(batch).total, before.total);
}

TEST(TrainTrainer, TeacherFolderErrorsNameTheFolderOrTheFile) {
  const auto too_few = write_teacher_folder("teachers-one", 1, 4);
  const auto teacher_data = [](const std::filesystem::path& dir) {
    return R"("source": "teacher_files", "validation_files": 1, "teacher_dir": ")" + dir.string() + "\"";
  };
  try {
    make_sample_source(parse_train_config(tiny_config("", teacher_data(too_few)), "tiny"));
    FAIL() << "a folder with only the held-out file must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(too_few.string()), std::string::npos) << e.what();
  }
  const auto short_clips = write_teacher_folder("teachers-short", 2, 2);  // 2 frames, training needs 3
  const auto source = make_sample_source(parse_train_config(tiny_config("", teacher_data(short_clips)), "tiny"));
  try {
    source->train_sample(0, 0);
    FAIL() << "a file with fewer than N + M frames must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("teacher0.npz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("observed + future"), std::string::npos) << e.what();
  }
}

// Issue 32: one NaN teacher file gave exit 0, total=nan in losses.csv and NaN weights. Training stops
// at the step that draws it, naming the file and the step, with the checkpoint before it kept.
TEST(TrainTrainer, ATeacherFolderWithOneNaNFileStopsAtItsStepAndKeepsTheLastCheckpoint) {
  const auto dir = write_teacher_folder("teachers-nan", 3, 4);  // teacher0 and 1 train, teacher2 validates
  const std::string data = R"("source": "teacher_files", "validation_files": 1, "teacher_dir": ")" + dir.string() + "\"";
  const TrainConfig config = parse_train_config(
      tiny_config(R"(, "stages": [{"name": "all", "steps": 12}], "checkpoint_every": 1, "validation_every": 100)", data),
      "tiny");
  // The file that step 0 does not draw, and the first step that does: the steps before it are good.
  const auto source = make_sample_source(config);
  const std::string first = source->train_sample(0, 0).description;
  const std::string poisoned = first == "teacher0.npz" ? "teacher1.npz" : "teacher0.npz";
  int bad_step = 1;
  while (bad_step < 12 && source->train_sample(bad_step, 0).description != poisoned) ++bad_step;
  ASSERT_LT(bad_step, 12) << "the draw never took " << poisoned;
  Prediction p = load_prediction(dir / poisoned);
  p.frames[1].local_points[7] = std::numeric_limits<float>::quiet_NaN();
  save_prediction(p, dir / poisoned);

  TrainOptions options;
  options.out = test::scratch_dir("teacher-nan-train") / "w.safetensors";
  options.progress = false;
  Trainer trainer(config, options);
  try {
    trainer.run();
    FAIL() << "trained on a NaN teacher";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind((dir / poisoned).string() + ": frame 1 has NaN or infinite local points", 0), 0u) << m;
    EXPECT_NE(m.find("stopped at step " + std::to_string(bad_step + 1)), std::string::npos) << m;
    EXPECT_NE(m.find("the checkpoint of step " + std::to_string(bad_step) + " "), std::string::npos) << m;
  }
  EXPECT_EQ(trainer.step(), bad_step);
  const std::filesystem::path checkpoints = options.out.string() + ".train";
  const auto state = nlohmann::json::parse(read_file(checkpoints / "state.json"));
  EXPECT_EQ(state["step"], bad_step);
  EXPECT_EQ(read_file(options.out), read_file(checkpoints / state["weights"].get<std::string>()));
  EXPECT_EQ(read_file(checkpoints / "losses.csv").find("nan"), std::string::npos);
}

// A non-finite loss that no file check catches (a teacher value that overflows in the loss, a
// diverging run) stops the step before the optimiser moves any weight.
TEST(TrainTrainer, ANonFiniteLossStopsTheStepBeforeTheWeightsChange) {
  const TrainConfig config = parse_train_config(tiny_config(R"(, "stages": [{"name": "all", "steps": 4}])"), "tiny");
  TrainOptions options;
  options.out = test::scratch_dir("nan-loss") / "w.safetensors";
  options.progress = false;
  Trainer trainer(config, options);
  TrainSample sample = make_sample_source(config)->train_sample(0, 0);
  sample.teacher[0].local_points[5] = std::numeric_limits<float>::infinity();
  const std::filesystem::path before = options.out.parent_path() / "before.safetensors",
                              after = options.out.parent_path() / "after.safetensors";
  trainer.write_weights(before);
  try {
    trainer.train_step({sample});
    FAIL() << "took a step on an infinite loss";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("training step 1: ", 0), 0u) << m;
    EXPECT_NE(m.find("on the batch of " + sample.description), std::string::npos) << m;
    EXPECT_NE(m.find("no checkpoint was written yet"), std::string::npos) << m;
  }
  EXPECT_EQ(trainer.step(), 0);
  trainer.write_weights(after);
  EXPECT_EQ(read_file(before), read_file(after));
}

}  // namespace
}  // namespace lfg::train
