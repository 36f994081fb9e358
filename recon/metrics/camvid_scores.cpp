#include "recon/metrics/camvid_scores.h"

#include "recon/error.h"
#include "recon/semantics.h"

namespace lfg::metrics {
namespace {

constexpr int kLightOrSign = static_cast<int>(SemanticClass::TrafficLight);

int merged(int c) { return c == static_cast<int>(SemanticClass::TrafficSign) ? kLightOrSign : c; }

// The class a label mask names (light-or-sign as one), or -1 for an unlabelled pixel.
int label_class(uint8_t mask) {
  if (mask == 0) return -1;
  for (int c = 0; c < kNumClasses; ++c)
    if (mask & (1u << c)) return merged(c);  // a two-class mask is light|sign: the first bit is light
  return -1;
}

}  // namespace

void CamvidScorer::add(const cv::Mat& allowed, const PredictedFrame& frame, int width, int height) {
  if (allowed.cols != width || allowed.rows != height || allowed.type() != CV_8U)
    throw Error("CamVid labels are " + std::to_string(allowed.cols) + "x" + std::to_string(allowed.rows) +
                ", the prediction " + std::to_string(width) + "x" + std::to_string(height));
  if (!frame.has_semantics()) throw Error("the prediction has no semantics to score against CamVid");
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const int gt = label_class(allowed.at<uint8_t>(y, x));
      if (gt < 0) continue;
      matrix_.add(gt, merged(frame.label(static_cast<size_t>(y) * width + x)));
    }
  ++frames_;
}

}  // namespace lfg::metrics
