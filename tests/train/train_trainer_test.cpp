// The training loop on a CI-sized student: a few steps on a fixed batch lower every loss, and a
// resumed run takes exactly the steps of an uninterrupted one.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "recon/train/samples.h"
#include "recon/train/trainer.h"
#include "tests/common/test_support.h"

namespace lfg::train {
namespace {

// A very small LFG (the lfg-tiny fixture's widths) on 56x42 frames: 2 observed + 1 future.
std::string tiny_config(const std::string& extra) {
  return R"({
    "model": {"enc_embed_dim": 32, "enc_depth": 1, "enc_num_heads": 2, "enc_img_size": 56,
              "dec_embed_dim": 32, "dec_depth": 2, "dec_num_heads": 2,
              "head_dec_embed_dim": 32, "head_dec_depth": 1, "head_dec_num_heads": 2,
              "point_dec_out_dim": 32, "camera_dec_out_dim": 16,
              "ar_n_layers": 1, "ar_n_heads": 4, "ar_d_ff": 96, "ar_max_spatial_len": 32,
              "segmentation_num_classes": 7, "motion_channels": 1},
    "input_width": 56, "input_height": 42, "observed": 2, "future": 1, "batch": 1, "threads": 1,
    "data": {"validation_clips": 1, "max_start_frame": 5})" +
         extra + "}";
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
    EXPECT_GT(before.terms[i], 0) << Trainer::term_names()[i];
    EXPECT_LT(after.terms[i], before.terms[i]) << Trainer::term_names()[i];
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
  Trainer second(config, part);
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

}  // namespace
}  // namespace lfg::train
