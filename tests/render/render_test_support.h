#pragma once
// Shared by the GL tests: one OSMesa context per test process, small test cameras, image comparison
// with a stated tolerance, and golden images in tests/render/golden/.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "render/camera.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "splat/cpu_rasterizer.h"

namespace lfg::render::test {

inline constexpr int kWidth = 160, kHeight = 96;

// The process-wide OSMesa context (made current) and a renderer on it.
Renderer& test_renderer();
// An orbit camera of kWidth x kHeight looking at TARGET.
Camera test_camera(const Eigen::Vector3f& target, float azimuth_deg, float elevation_deg, float distance);
splat::PinholeView pinhole_view(const Camera& camera);

struct ImageDiff {
  double mean = 0;            // mean absolute difference over all channels (8-bit levels)
  int max = 0;                // largest absolute difference
  double fraction_over = 0;   // fraction of pixels with any channel differing by more than the tolerance
};
ImageDiff compare(const cv::Mat& a, const cv::Mat& b, int tolerance);

// Compares IMAGE (RGBA8) with tests/render/golden/NAME.png: max abs diff <= 2 on at least 99.9% of
// pixels. A missing golden is written to the build folder as a candidate to inspect, and the test fails.
void expect_matches_golden(const cv::Mat& image, const std::string& name);

}  // namespace lfg::render::test
