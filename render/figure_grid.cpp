#include "render/figure_grid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string>

#include "recon/error.h"
#include "recon/network_view.h"
#include "recon/semantics.h"
#include "render/color_maps.h"

namespace lfg::render {
namespace {

const cv::Scalar kWhite(255, 255, 255), kText(30, 30, 30);
const cv::Scalar kBlue(40, 110, 255), kRed(235, 40, 40);  // RGB order: the figure is built as RGB
constexpr int kMargin = 6, kLabelWidth = 118, kHeaderHeight = 26;

cv::Mat from_rgb_bytes(const std::vector<uint8_t>& rgb, int width, int height) {
  return cv::Mat(height, width, CV_8UC3, const_cast<uint8_t*>(rgb.data())).clone();
}

// Near and far depths of the observed frames of the window (2nd and 98th percentiles of valid depths;
// zero-confidence pixels such as ground-truth sky are left out so they do not stretch the range).
std::pair<float, float> depth_range(const std::vector<const PredictedFrame*>& frames, size_t pixels) {
  std::vector<float> d;
  for (const PredictedFrame* f : frames) {
    if (f->local_points.size() < pixels * 3) continue;
    for (size_t i = 0; i < pixels; i += 7) {  // a sample is plenty for percentiles
      const float z = f->depth(i);
      const bool confident = f->confidence.size() != pixels || f->confidence[i] > 0;
      if (std::isfinite(z) && z > 0 && confident) d.push_back(z);
    }
  }
  if (d.empty()) return {0.5f, 100.0f};
  std::sort(d.begin(), d.end());
  return {std::max(1e-3f, d[d.size() * 2 / 100]), std::max(d[d.size() * 98 / 100], d[d.size() * 2 / 100] * 1.01f)};
}

cv::Mat rgb_of(const PredictedFrame& frame, const Prediction& pred, const Clip* clip) {
  if (frame.image.size() == pred.pixels() * 3) return from_rgb_bytes(frame.image, pred.width, pred.height);
  if (clip)
    for (size_t i = 0; i < clip->size(); ++i)
      if (clip->frame_index[i] == frame.frame_index)  // cut as the network saw it (crop or pad)
        return prediction_network_view(pred, clip->width(), clip->height()).apply(clip->frames[i]);
  return {};
}

const PredictedFrame* ref_frame(const Prediction* ref, int frame_index) {
  if (!ref) return nullptr;
  for (const auto& f : ref->frames)
    if (f.frame_index == frame_index && !f.is_future) return &f;
  for (const auto& f : ref->frames)
    if (f.frame_index == frame_index) return &f;
  return nullptr;
}

void put_text(cv::Mat& img, const std::string& text, cv::Point at, const cv::Scalar& color, double scale = 0.5,
              int thickness = 1) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

cv::Mat placeholder(int width, int height, const std::string& text) {
  cv::Mat out(height, width, CV_8UC3, cv::Scalar(235, 235, 235));
  put_text(out, text, {8, height / 2}, cv::Scalar(120, 120, 120));
  return out;
}

}  // namespace

cv::Mat depth_image(const PredictedFrame& frame, int width, int height, float near_depth, float far_depth) {
  cv::Mat out(height, width, CV_8UC3, cv::Scalar(0, 0, 0));
  if (frame.local_points.size() < static_cast<size_t>(width) * height * 3) return out;
  const float inv_near = 1 / near_depth, inv_far = 1 / far_depth;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float z = frame.depth(static_cast<size_t>(y) * width + x);
      if (!(std::isfinite(z) && z > 0)) continue;
      const Rgb8 c = turbo((1 / z - inv_far) / (inv_near - inv_far));
      out.at<cv::Vec3b>(y, x) = {c[0], c[1], c[2]};
    }
  return out;
}

cv::Mat semantic_image(const PredictedFrame& frame, int width, int height) {
  cv::Mat out(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Rgb8 c = class_color(frame.label(static_cast<size_t>(y) * width + x));
      out.at<cv::Vec3b>(y, x) = {c[0], c[1], c[2]};
    }
  return out;
}

cv::Mat motion_image(const PredictedFrame& frame, int width, int height) {
  cv::Mat out(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const Rgb8 c = magma(frame.motion[static_cast<size_t>(y) * width + x]);
      out.at<cv::Vec3b>(y, x) = {c[0], c[1], c[2]};
    }
  return out;
}

void draw_dashed_rect(cv::Mat& image, const cv::Rect& r, const cv::Scalar& color, int thickness, int dash, int gap) {
  const cv::Point corners[4] = {r.tl(), {r.x + r.width - 1, r.y}, {r.x + r.width - 1, r.y + r.height - 1},
                                {r.x, r.y + r.height - 1}};
  for (int side = 0; side < 4; ++side) {
    const cv::Point a = corners[side], b = corners[(side + 1) % 4];
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    for (double s = 0; s < length; s += dash + gap) {
      const double e = std::min(length, s + dash);
      const cv::Point p(a.x + static_cast<int>((b.x - a.x) * s / length), a.y + static_cast<int>((b.y - a.y) * s / length));
      const cv::Point q(a.x + static_cast<int>((b.x - a.x) * e / length), a.y + static_cast<int>((b.y - a.y) * e / length));
      cv::line(image, p, q, color, thickness, cv::LINE_8);
    }
  }
}

cv::Mat make_figure(const Prediction& pred, const Clip* clip, const Prediction* ref, const FigureOptions& options) {
  const auto frames = pred.window_frames(options.window);
  if (frames.empty())
    throw Error("the prediction has no window " + std::to_string(options.window) + " (it has " +
                std::to_string(pred.num_windows()) + ")");
  const int w = pred.width, h = pred.height;
  for (const Prediction* p : {&pred, ref})
    if (p && (p->width <= 0 || p->height <= 0))
      throw Error(std::string(p == ref ? "the reference's" : "the prediction's") + " frames are " +
                  std::to_string(p->width) + "x" + std::to_string(p->height) + " pixels");
  const bool semantics = frames[0]->has_semantics(), motion = frames[0]->has_motion();
  const bool ref_semantics = ref && !ref->frames.empty() && ref->frames[0].has_semantics();
  const bool ref_motion = ref && !ref->frames.empty() && ref->frames[0].has_motion();
  std::vector<std::string> columns = {"RGB", "depth"};
  if (semantics) columns.push_back("semantics");
  if (motion) columns.push_back("motion");
  if (ref) {
    columns.push_back("ref depth");
    if (ref_semantics) columns.push_back("ref semantics");
    if (ref_motion) columns.push_back("ref motion");
  }
  std::vector<const PredictedFrame*> observed;
  for (const PredictedFrame* f : frames)
    if (!f->is_future) observed.push_back(f);
  const auto [near_depth, far_depth] = depth_range(observed.empty() ? frames : observed, pred.pixels());
  // The reference has its own scale (metric ground truth against a prediction's arbitrary scale).
  std::vector<const PredictedFrame*> ref_observed;
  if (ref)
    for (const PredictedFrame* f : observed.empty() ? frames : observed)
      if (const PredictedFrame* g = ref_frame(ref, f->frame_index)) ref_observed.push_back(g);
  const auto [ref_near, ref_far] = ref ? depth_range(ref_observed, ref->pixels()) : std::pair<float, float>{near_depth, far_depth};

  const int cw = options.cell_width, ch = std::max(1, cw * h / w);
  const int cols = static_cast<int>(columns.size()), rows = static_cast<int>(frames.size());
  const int legend_height = semantics || ref_semantics ? 26 : 0;
  cv::Mat fig(kHeaderHeight + rows * (ch + kMargin) + kMargin + legend_height, kLabelWidth + cols * (cw + kMargin) + kMargin, CV_8UC3,
              kWhite);
  for (int c = 0; c < cols; ++c) put_text(fig, columns[c], {kLabelWidth + c * (cw + kMargin) + 4, 18}, kText, 0.55);

  for (int r = 0; r < rows; ++r) {
    const PredictedFrame& f = *frames[r];
    const int y = kHeaderHeight + r * (ch + kMargin);
    const cv::Scalar label_color = f.is_future ? kRed : kBlue;
    put_text(fig, f.is_future ? "future" : "observed", {6, y + ch / 2 - 6}, label_color, 0.55, 2);
    char when[32];
    std::snprintf(when, sizeof when, "t=%.2fs", f.time);
    put_text(fig, "frame " + std::to_string(f.frame_index), {6, y + ch / 2 + 14}, label_color, 0.4);
    put_text(fig, when, {6, y + ch / 2 + 30}, label_color, 0.4);
    std::vector<cv::Mat> cells;
    cv::Mat rgb = rgb_of(f, pred, clip);
    if (rgb.empty())
      throw Error("frame " + std::to_string(f.frame_index) + " has no image in the prediction; pass --clip");
    cells.push_back(rgb);
    cells.push_back(depth_image(f, w, h, near_depth, far_depth));
    if (semantics) cells.push_back(semantic_image(f, w, h));
    if (motion) cells.push_back(motion_image(f, w, h));
    if (ref) {
      const PredictedFrame* g = ref_frame(ref, f.frame_index);
      const int rw = ref->width, rh = ref->height;
      cells.push_back(g ? depth_image(*g, rw, rh, ref_near, ref_far) : placeholder(w, h, "no reference"));
      if (ref_semantics) cells.push_back(g ? semantic_image(*g, rw, rh) : placeholder(w, h, "no reference"));
      if (ref_motion) cells.push_back(g ? motion_image(*g, rw, rh) : placeholder(w, h, "no reference"));
    }
    for (int c = 0; c < cols; ++c) {
      const cv::Rect rect(kLabelWidth + c * (cw + kMargin), y, cw, ch);
      cv::Mat cell;
      cv::resize(cells[c], cell, rect.size(), 0, 0, c == 0 ? cv::INTER_AREA : cv::INTER_NEAREST);
      cell.copyTo(fig(rect));
      if (f.is_future) draw_dashed_rect(fig, rect, kRed, 2);
    }
  }
  if (legend_height > 0) {  // the semantic palette
    int x = kLabelWidth;
    const int y = fig.rows - legend_height + 4;
    for (int k = 0; k < kNumClasses; ++k) {
      const Rgb8 c = class_color(k);
      cv::rectangle(fig, cv::Rect(x, y, 16, 16), cv::Scalar(c[0], c[1], c[2]), cv::FILLED);
      put_text(fig, kClassNames[k], {x + 20, y + 13}, kText, 0.45);
      x += 28 + static_cast<int>(std::strlen(kClassNames[k])) * 9;
    }
  }
  return fig;
}

}  // namespace lfg::render
