#pragma once
// PNG files of 8-bit images, encoded in memory and written atomically (recon/atomic_file.h): the one
// writer of rendered pictures, figures, screenshots, class maps, COLMAP images and the sky map.
#include <filesystem>
#include <opencv2/core.hpp>

namespace lfg {

// IMAGE is CV_8UC1 grey, CV_8UC3 RGB or CV_8UC4 RGBA (R first, as the renderer and the frames hold
// them). Throws lfg::Error naming PATH.
void write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace lfg
