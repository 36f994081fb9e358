#include "recon/gray_image.h"

#include <opencv2/imgproc.hpp>

namespace lfg {

cv::Mat gray_image(const PredictedFrame& frame, int width, int height) {
  const cv::Mat rgb(height, width, CV_8UC3, const_cast<uint8_t*>(frame.image.data()));
  cv::Mat gray;
  cv::cvtColor(rgb, gray, cv::COLOR_RGB2GRAY);
  return gray;
}

}  // namespace lfg
