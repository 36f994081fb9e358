#include "recon/train/augment.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lfg::train {

PhotometricParams draw_photometric(const AugmentConfig& c, std::mt19937_64& rng) {
  PhotometricParams p;
  if (!c.enabled) return p;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto factor = [&](double amount) { return 1.0 + amount * (2.0 * unit(rng) - 1.0); };
  p.brightness = factor(c.brightness);
  p.contrast = factor(c.contrast);
  p.saturation = factor(c.saturation);
  p.hue_shift = c.hue * (2.0 * unit(rng) - 1.0);
  p.grayscale = unit(rng) < c.grayscale_p;
  if (unit(rng) < c.blur_p) p.blur_sigma = c.blur_sigma_min + (c.blur_sigma_max - c.blur_sigma_min) * unit(rng);
  if (c.white_balance > 0)
    for (double& g : p.channel_gain) g = factor(c.white_balance);
  if (c.noise_sigma_max > 0) {
    p.noise_sigma = c.noise_sigma_max * unit(rng);
    p.noise_seed = rng();
  }
  if (c.jpeg_p > 0 && unit(rng) < c.jpeg_p)
    p.jpeg_quality = c.jpeg_quality_min + static_cast<int>((95 - c.jpeg_quality_min) * unit(rng) + 0.5);
  return p;
}

cv::Mat apply_photometric(const cv::Mat& rgb, const PhotometricParams& p) {
  cv::Mat f;
  rgb.convertTo(f, CV_32FC3, 1.0 / 255.0);
  f *= p.brightness;
  cv::Mat gray;
  cv::cvtColor(cv::min(cv::max(f, 0.0), 1.0), gray, cv::COLOR_RGB2GRAY);
  const double mean_gray = cv::mean(gray)[0];
  f.convertTo(f, -1, p.contrast, mean_gray * (1.0 - p.contrast));  // blend with the mean grey
  f = cv::min(cv::max(f, 0.0), 1.0);
  if (p.saturation != 1.0 || p.hue_shift != 0.0) {
    cv::Mat hsv;
    cv::cvtColor(f, hsv, cv::COLOR_RGB2HSV);  // float: H in [0,360), S, V in [0,1]
    std::vector<cv::Mat> ch;
    cv::split(hsv, ch);
    ch[0] += p.hue_shift * 360.0;
    cv::Mat below = ch[0] < 0, above = ch[0] >= 360;
    cv::add(ch[0], 360.0, ch[0], below);
    cv::subtract(ch[0], 360.0, ch[0], above);
    ch[1] = cv::min(ch[1] * p.saturation, 1.0);
    cv::merge(ch, hsv);
    cv::cvtColor(hsv, f, cv::COLOR_HSV2RGB);
  }
  if (p.grayscale) {
    cv::cvtColor(f, gray, cv::COLOR_RGB2GRAY);
    cv::cvtColor(gray, f, cv::COLOR_GRAY2RGB);
  }
  if (p.blur_sigma > 0) cv::GaussianBlur(f, f, cv::Size(0, 0), p.blur_sigma);
  if (p.channel_gain != std::array<double, 3>{1, 1, 1})
    cv::multiply(f, cv::Scalar(p.channel_gain[0], p.channel_gain[1], p.channel_gain[2]), f);
  if (p.noise_sigma > 0) {
    cv::Mat noise(f.size(), f.type());
    cv::RNG rng(p.noise_seed);  // the same noise for the same draw: a sample is reproducible
    rng.fill(noise, cv::RNG::NORMAL, 0.0, p.noise_sigma);
    f += noise;
  }
  cv::Mat out;
  f.convertTo(out, CV_8UC3, 255.0);  // saturates to 0..255
  if (p.jpeg_quality > 0) {
    std::vector<uint8_t> bytes;
    cv::Mat bgr;
    cv::cvtColor(out, bgr, cv::COLOR_RGB2BGR);
    cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, p.jpeg_quality});
    cv::cvtColor(cv::imdecode(bytes, cv::IMREAD_COLOR), out, cv::COLOR_BGR2RGB);
  }
  return out;
}

}  // namespace lfg::train
