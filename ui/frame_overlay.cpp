#include "ui/frame_overlay.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "recon/semantics.h"
#include "render/color_maps.h"

namespace lfg::ui {

int predicted_frame_index(const std::vector<PredictedFrame>& frames, const SceneCamera& cam) {
  for (size_t k = 0; k < frames.size(); ++k) {
    const PredictedFrame& f = frames[k];
    if (f.frame_index == cam.frame_index && f.is_future == cam.is_future && (!cam.is_future || f.window == cam.window))
      return static_cast<int>(k);
  }
  return -1;
}

const PredictedFrame* find_predicted_frame(const Prediction& prediction, const SceneCamera& cam) {
  const int k = predicted_frame_index(prediction.frames, cam);
  return k < 0 ? nullptr : &prediction.frames[k];
}

namespace {

// The overlay map coloured at the prediction's size; empty when the frame lacks that map.
cv::Mat overlay_colors(const PredictedFrame& f, int width, int height, FrameOverlay overlay) {
  const size_t n = static_cast<size_t>(width) * height;
  cv::Mat out(height, width, CV_8UC3);
  auto put = [&](size_t i, const render::Rgb8& c) {
    out.at<cv::Vec3b>(static_cast<int>(i / width), static_cast<int>(i % width)) = {c[0], c[1], c[2]};
  };
  switch (overlay) {
    case FrameOverlay::None: return {};
    case FrameOverlay::Semantic:
      if (f.semantics.size() != n * kNumClasses) return {};
      for (size_t i = 0; i < n; ++i) put(i, render::class_color(f.label(i)));
      return out;
    case FrameOverlay::Motion:
      if (f.motion.size() != n) return {};
      for (size_t i = 0; i < n; ++i) put(i, render::magma(f.motion[i]));
      return out;
    case FrameOverlay::Confidence:
      if (f.confidence.size() != n) return {};
      for (size_t i = 0; i < n; ++i) put(i, render::magma(f.confidence[i]));
      return out;
    case FrameOverlay::Depth: {
      if (f.local_points.size() != n * 3) return {};
      // Normalised by the frame's own 2nd..98th percentile of valid depths, near blue, far red.
      std::vector<float> depths;
      for (size_t i = 0; i < n; ++i)
        if (std::isfinite(f.depth(i)) && f.depth(i) > 0) depths.push_back(f.depth(i));
      if (depths.empty()) return {};
      std::sort(depths.begin(), depths.end());
      const float lo = depths[depths.size() / 50], hi = depths[depths.size() * 49 / 50];
      for (size_t i = 0; i < n; ++i) {
        const float d = f.depth(i);
        put(i, std::isfinite(d) && d > 0 ? render::turbo((d - lo) / std::max(hi - lo, 1e-6f)) : render::Rgb8{0, 0, 0});
      }
      return out;
    }
  }
  return {};
}

}  // namespace

cv::Mat frame_picture(const SceneCamera& cam, const PredictedFrame* frame, int width, int height, FrameOverlay overlay) {
  cv::Mat colors = frame && width > 0 && height > 0 ? overlay_colors(*frame, width, height, overlay) : cv::Mat();
  if (cam.image.empty()) return colors;
  cv::Mat picture = cam.image.clone();
  if (colors.empty()) return picture;
  cv::resize(colors, colors, picture.size(), 0, 0, cv::INTER_NEAREST);
  cv::addWeighted(picture, 0.5, colors, 0.5, 0, picture);
  return picture;
}

}  // namespace lfg::ui
