#include "recon/train/augment.h"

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
  cv::Mat out;
  f.convertTo(out, CV_8UC3, 255.0);
  return out;
}

}  // namespace lfg::train
