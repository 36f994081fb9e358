#pragma once
// Student-only photometric augmentation (supplement A, VGGT-style): colour jitter of brightness,
// contrast and saturation by up to +-40 % and hue by up to +-10 % of the hue circle, grayscale with
// probability 0.1, Gaussian blur with probability 0.2 and sigma in [0.1, 2]. One draw per clip, so
// the frames of a clip stay consistent with each other. The teacher sees the original frames.
// Optional sensor effects for real cameras (issue 13 item 2; off by default, drawn after the
// others so configs without them draw exactly what they always did): a white balance of per-channel
// gains, Gaussian sensor noise, and JPEG compression.
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "recon/train/train_config.h"

namespace lfg::train {

struct PhotometricParams {
  double brightness = 1, contrast = 1, saturation = 1, hue_shift = 0;  // factors; hue in turns
  bool grayscale = false;
  double blur_sigma = 0;  // 0 = no blur
  std::array<double, 3> channel_gain{1, 1, 1};  // white balance, RGB
  double noise_sigma = 0;                       // in [0,1] units
  int jpeg_quality = 0;                         // 0 = no compression
  uint64_t noise_seed = 0;
};

PhotometricParams draw_photometric(const AugmentConfig& config, std::mt19937_64& rng);
// RGB8 in, RGB8 out (same size).
cv::Mat apply_photometric(const cv::Mat& rgb, const PhotometricParams& params);

}  // namespace lfg::train
