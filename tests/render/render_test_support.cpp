#include "tests/render/render_test_support.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace lfg::render::test {

Renderer& test_renderer() {
  static std::unique_ptr<GlContext> context = create_offscreen_context(ContextKind::OSMesa);
  static Renderer renderer;
  context->make_current();
  return renderer;
}

Camera test_camera(const Eigen::Vector3f& target, float azimuth_deg, float elevation_deg, float distance) {
  OrbitView v;
  v.target = target;
  v.azimuth_deg = azimuth_deg;
  v.elevation_deg = elevation_deg;
  v.distance = distance;
  v.fov_y_deg = 45;
  return orbit_camera(v, kWidth, kHeight);
}

splat::PinholeView pinhole_view(const Camera& camera) {
  splat::PinholeView v;
  v.world_to_camera = camera.world_to_camera();
  v.fx = camera.intrinsics.fx;
  v.fy = camera.intrinsics.fy;
  v.cx = camera.intrinsics.cx;
  v.cy = camera.intrinsics.cy;
  v.width = camera.width;
  v.height = camera.height;
  v.near_plane = camera.near_plane;
  return v;
}

ImageDiff compare(const cv::Mat& a, const cv::Mat& b, int tolerance) {
  ImageDiff d;
  if (a.size() != b.size() || a.type() != b.type()) {
    d.max = 255;
    d.mean = 255;
    d.fraction_over = 1;
    return d;
  }
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = cv::mean(diff);
  d.mean = (m[0] + m[1] + m[2] + m[3]) / a.channels();
  double max_value = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_value);
  d.max = static_cast<int>(max_value);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  cv::Mat worst = channels[0];
  for (const auto& c : channels) worst = cv::max(worst, c);
  d.fraction_over = static_cast<double>(cv::countNonZero(worst > tolerance)) / worst.total();
  return d;
}

void expect_matches_golden(const cv::Mat& image, const std::string& name) {
  const std::filesystem::path golden = std::filesystem::path(LFG_SOURCE_DIR) / "tests/render/golden" / (name + ".png");
  cv::Mat bgra;
  cv::cvtColor(image, bgra, cv::COLOR_RGBA2BGRA);
  if (!std::filesystem::exists(golden)) {
    const std::filesystem::path candidate = std::filesystem::path(LFG_BINARY_DIR) / "golden_candidates" / (name + ".png");
    std::filesystem::create_directories(candidate.parent_path());
    cv::imwrite(candidate.string(), bgra);
    ADD_FAILURE() << "no golden image " << golden << "; inspect the candidate " << candidate;
    return;
  }
  const cv::Mat expected = cv::imread(golden.string(), cv::IMREAD_UNCHANGED);
  const ImageDiff d = compare(bgra, expected, 2);
  EXPECT_LE(d.fraction_over, 0.001) << name << ": " << d.fraction_over * 100 << "% of pixels differ by more than 2 (max "
                                    << d.max << ", mean " << d.mean << ")";
}

}  // namespace lfg::render::test
