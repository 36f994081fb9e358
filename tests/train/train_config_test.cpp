// Training config parsing, the learning-rate schedule and the student-only augmentation.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "recon/error.h"
#include "recon/train/augment.h"
#include "recon/train/schedule.h"
#include "recon/train/train_config.h"

namespace lfg::train {
namespace {

const char* kModel = R"("model": {"enc_embed_dim": 64, "enc_depth": 2, "dec_embed_dim": 64, "dec_depth": 2,
                                  "dec_num_heads": 4, "head_dec_embed_dim": 64, "head_dec_depth": 1,
                                  "head_dec_num_heads": 4, "ar_n_layers": 2, "ar_n_heads": 4,
                                  "segmentation_num_classes": 7, "motion_channels": 1})";

TEST(TrainConfig, ReadsTheModelAndTheRecipe) {
  const TrainConfig c = parse_train_config(std::string("{") + kModel + R"(, "stages": [{"name": "geometry", "steps": 10},
      {"name": "motion", "steps": 5}], "optimizer": {"lr": 0.002}})", "c.json");
  EXPECT_EQ(c.model.encoder.dim, 64);
  EXPECT_EQ(c.model.decoder.heads, 4);
  EXPECT_EQ(c.model.ar.dim, 128);  // the AR transformer works on the concatenated 2C tokens
  EXPECT_EQ(c.model.ar.mlp, 192);
  EXPECT_EQ(c.model.future_frames, 3);
  EXPECT_EQ(c.total_steps(), 15);
  EXPECT_EQ(c.stage_at(9).name, "geometry");
  EXPECT_EQ(c.stage_at(10).name, "motion");
  EXPECT_DOUBLE_EQ(c.optim.lr, 0.002);
  EXPECT_DOUBLE_EQ(c.losses.future, 10.0);
  EXPECT_EQ(c.data.hz, (std::vector<double>{2, 5, 10}));
  // The stored config reads back to the same config.
  EXPECT_EQ(parse_train_config(c.to_json(), "again").to_json(), c.to_json());
}

// The photometric term's future weight is the losses' `future` unless the config gives its own, so
// configs from before the key train as they did.
TEST(TrainConfig, ThePhotometricFutureWeightFollowsFutureUnlessGiven) {
  const TrainConfig older = parse_train_config(std::string("{") + kModel + R"(, "losses": {"future": 4}})", "old.json");
  EXPECT_DOUBLE_EQ(older.losses.photometric_future, 4.0);
  const TrainConfig own =
      parse_train_config(std::string("{") + kModel + R"(, "losses": {"future": 4, "photometric_future": 1}})", "new.json");
  EXPECT_DOUBLE_EQ(own.losses.photometric_future, 1.0);
  EXPECT_DOUBLE_EQ(own.losses.future, 4.0);
  EXPECT_DOUBLE_EQ(parse_train_config(own.to_json(), "again").losses.photometric_future, 1.0);
}

// The switches a later stage turned on (the residual warp, the road term per row) are off unless a
// config asks for them, and only a config that asks records them, so the stored configs of the stages
// before them read back exactly as they were written.
TEST(TrainConfig, LaterLossSwitchesAreOffUnlessAskedAndRecordedOnlyWhereOn) {
  const std::vector<std::pair<std::string, bool LossConfig::*>> switches = {
      {"residual_warp", &LossConfig::residual_warp}, {"road_geometry_per_row", &LossConfig::road_geometry_per_row}};
  const TrainConfig older = parse_train_config(std::string("{") + kModel + "}", "old.json");
  for (const auto& [key, member] : switches) {
    SCOPED_TRACE(key);
    EXPECT_FALSE(older.losses.*member);
    EXPECT_EQ(older.to_json().find(key), std::string::npos);
    const TrainConfig own =
        parse_train_config(std::string("{") + kModel + R"(, "losses": {")" + key + R"(": true}})", "new.json");
    EXPECT_TRUE(own.losses.*member);
    EXPECT_TRUE(parse_train_config(own.to_json(), "again").losses.*member);
  }
}

TEST(TrainConfig, RejectsUnknownKeysAndBadSizes) {
  auto error_of = [](const std::string& text) {
    try {
      parse_train_config(text, "c.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(std::string("{") + kModel + R"(, "optimiser": {}})"),
            "c.json: config .optimiser is not a known key");
  EXPECT_NE(error_of(std::string("{") + kModel + R"(, "input_width": 100})").find("multiples of the patch size"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"batch": 2})").find("model is missing"), std::string::npos);
  EXPECT_NE(error_of(std::string("{") + kModel + R"(, "stages": [{"name": "semantics", "steps": 1}]})").find("semantics"),
            std::string::npos);
}

TEST(TrainSchedule, WarmsUpLinearlyThenDecaysByCosine) {
  OptimConfig o;
  o.lr = 1e-3;
  o.warmup_steps = 10;
  o.warmup_start = 0.1;
  o.final_lr = 0.0;
  EXPECT_NEAR(learning_rate(o, 0, 100), 1e-4, 1e-12);
  EXPECT_NEAR(learning_rate(o, 5, 100), 5.5e-4, 1e-12);
  EXPECT_NEAR(learning_rate(o, 10, 100), 1e-3, 1e-12);
  EXPECT_NEAR(learning_rate(o, 99, 100), 0.0, 1e-12);
  EXPECT_NEAR(learning_rate(o, 54, 100), 1e-3 * 0.5 * (1 + std::cos(M_PI * 44 / 89.0)), 1e-12);  // decay over 89 steps
  for (int s = 11; s < 100; ++s) EXPECT_LE(learning_rate(o, s, 100), learning_rate(o, s - 1, 100));
}

cv::Mat test_image() {
  cv::Mat img(20, 30, CV_8UC3);
  cv::randu(img, 0, 255);
  return img;
}

TEST(TrainAugment, NeutralParametersKeepTheImage) {
  const cv::Mat img = test_image();
  const cv::Mat out = apply_photometric(img, PhotometricParams{});
  EXPECT_LE(cv::norm(img, out, cv::NORM_INF), 1.0);
}

TEST(TrainAugment, GrayscaleGivesEqualChannelsAndDrawsFollowTheConfig) {
  PhotometricParams p;
  p.grayscale = true;
  std::vector<cv::Mat> ch;
  cv::split(apply_photometric(test_image(), p), ch);
  EXPECT_EQ(cv::norm(ch[0], ch[1], cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(ch[1], ch[2], cv::NORM_INF), 0.0);

  AugmentConfig c;
  std::mt19937_64 rng(3);
  int gray = 0, blur = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const PhotometricParams d = draw_photometric(c, rng);
    EXPECT_GE(d.brightness, 0.6);
    EXPECT_LE(d.brightness, 1.4);
    EXPECT_LE(std::abs(d.hue_shift), 0.1);
    gray += d.grayscale;
    if (d.blur_sigma > 0) {
      ++blur;
      EXPECT_GE(d.blur_sigma, 0.1);
      EXPECT_LE(d.blur_sigma, 2.0);
    }
  }
  EXPECT_NEAR(gray / double(n), 0.1, 0.02);
  EXPECT_NEAR(blur / double(n), 0.2, 0.03);
  c.enabled = false;
  const PhotometricParams off = draw_photometric(c, rng);
  EXPECT_EQ(off.brightness, 1.0);
  EXPECT_FALSE(off.grayscale);
}


TEST(TrainAugment, SensorEffectsAreOffByDefaultAndDoWhatTheySay) {
  // Off by default: the default config draws exactly what it drew before they existed (the same
  // random stream, the same parameters), so older stage configs reproduce.
  AugmentConfig c;
  std::mt19937_64 a(11), b(11);
  const PhotometricParams d = draw_photometric(c, a);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 6; ++i) unit(b);  // brightness, contrast, saturation, hue, grayscale, blur
  EXPECT_EQ(a(), b());
  EXPECT_EQ(d.channel_gain, (std::array<double, 3>{1, 1, 1}));
  EXPECT_EQ(d.noise_sigma, 0.0);
  EXPECT_EQ(d.jpeg_quality, 0);

  const cv::Mat grey(24, 32, CV_8UC3, cv::Scalar(100, 100, 100));
  PhotometricParams wb;
  wb.channel_gain = {1.2, 1.0, 0.8};
  const cv::Vec3b px = apply_photometric(grey, wb).at<cv::Vec3b>(5, 5);
  EXPECT_NEAR(px[0], 120, 1);
  EXPECT_NEAR(px[1], 100, 1);
  EXPECT_NEAR(px[2], 80, 1);
  PhotometricParams noisy;
  noisy.noise_sigma = 0.05;
  noisy.noise_seed = 5;
  const cv::Mat n1 = apply_photometric(grey, noisy), n2 = apply_photometric(grey, noisy);
  EXPECT_EQ(cv::norm(n1, n2, cv::NORM_INF), 0.0);  // reproducible
  cv::Scalar mean, sd;
  cv::meanStdDev(n1.reshape(1), mean, sd);
  EXPECT_NEAR(sd[0], 0.05 * 255, 1.5);
  PhotometricParams jpeg;
  jpeg.jpeg_quality = 10;
  const cv::Mat img = test_image();
  const cv::Mat compressed = apply_photometric(img, jpeg);
  EXPECT_EQ(compressed.size(), img.size());
  EXPECT_GT(cv::norm(img, compressed, cv::NORM_L1) / img.total(), 10.0);  // random pixels do not survive quality 10

  c.white_balance = 0.15;
  c.noise_sigma_max = 0.02;
  c.jpeg_p = 1.0;
  for (int i = 0; i < 200; ++i) {
    const PhotometricParams r = draw_photometric(c, a);
    for (double g : r.channel_gain) EXPECT_TRUE(g >= 0.85 && g <= 1.15) << g;
    EXPECT_LE(r.noise_sigma, 0.02);
    EXPECT_TRUE(r.jpeg_quality >= 30 && r.jpeg_quality <= 95) << r.jpeg_quality;
  }
}

}  // namespace
}  // namespace lfg::train
