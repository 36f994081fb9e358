#include "recon/png_file.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "recon/atomic_file.h"
#include "recon/error.h"

namespace lfg {

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    throw file_error(path.string(), "can only write 8-bit grey, RGB or RGBA images");
  cv::Mat bgr = image;  // OpenCV's channel order
  if (image.channels() == 3) cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  if (image.channels() == 4) cv::cvtColor(image, bgr, cv::COLOR_RGBA2BGRA);
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", bgr, bytes)) throw file_error(path.string(), "PNG encoding failed");
  write_file_atomic(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace lfg
