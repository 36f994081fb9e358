#pragma once
// PNG output of rendered images and figures: encoded in memory, written atomically.
#include <filesystem>
#include <opencv2/core.hpp>

namespace lfg::render {

// IMAGE is CV_8UC3 RGB or CV_8UC4 RGBA (R first, as the renderer returns). Throws lfg::Error naming PATH.
void write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace lfg::render
