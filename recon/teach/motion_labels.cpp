#include "recon/teach/motion_labels.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "recon/error.h"
#include "recon/fusion/object_regions.h"
#include "recon/gray_image.h"
#include "recon/semantics.h"

namespace lfg::teach {
namespace {

// Pixels of a frame that may belong to a moving object (CV_8U, 255): its vehicle and person pixels.
cv::Mat movable_pixels(const PredictedFrame& f, int w, int h) {
  cv::Mat mask = cv::Mat::zeros(h, w, CV_8U);
  for (size_t p = 0; p < static_cast<size_t>(w) * h; ++p)
    if (can_move(static_cast<SemanticClass>(f.label(p)))) mask.data[p] = 255;
  return mask;
}

// Mean distance of the window's points from their cameras (pi3's normalisation of a window).
double mean_distance(const std::vector<PredictedFrame>& window) {
  double sum = 0;
  size_t n = 0;
  for (const PredictedFrame& f : window)
    for (size_t p = 0; p + 2 < f.local_points.size(); p += 3) {
      if (!(f.local_points[p + 2] > 0)) continue;
      sum += std::sqrt(f.local_points[p] * f.local_points[p] + f.local_points[p + 1] * f.local_points[p + 1] +
                       f.local_points[p + 2] * f.local_points[p + 2]);
      ++n;
    }
  return n ? sum / n : 0.0;
}

struct Track {
  float x, y;
  bool alive = true;
};

int pixel_at(float x, float y, int w, int h) {
  const int xi = static_cast<int>(std::lround(x)), yi = static_cast<int>(std::lround(y));
  return xi < 0 || yi < 0 || xi >= w || yi >= h ? -1 : yi * w + xi;
}

bool world_point(const PredictedFrame& f, int pixel, Eigen::Vector3d& out) {
  if (!(f.local_points[3 * pixel + 2] > 0)) return false;
  out = Eigen::Vector3d(f.world_points[3 * pixel], f.world_points[3 * pixel + 1], f.world_points[3 * pixel + 2]);
  return true;
}

double median_norm(std::vector<double> (&axes)[3]) {
  Eigen::Vector3d m;
  for (int i = 0; i < 3; ++i) {
    std::nth_element(axes[i].begin(), axes[i].begin() + axes[i].size() / 2, axes[i].end());
    m[i] = axes[i][axes[i].size() / 2];
  }
  return m.norm();
}

}  // namespace

MotionLabelReport label_motion(std::vector<PredictedFrame>& window, int w, int h, const MotionLabelOptions& o) {
  const size_t n = window.size(), pixels = static_cast<size_t>(w) * h;
  for (const PredictedFrame& f : window)
    if (f.image.size() != pixels * 3 || f.world_points.size() != pixels * 3 || f.local_points.size() != pixels * 3 ||
        f.has_semantics() != window.front().has_semantics())
      throw Error("label_motion: every frame needs its image and points at the window's size, and all or none semantics");
  for (PredictedFrame& f : window) f.motion.assign(pixels, 0.0f);
  MotionLabelReport report;
  // The instances are the segmentation's vehicle and person regions: without semantics there are none.
  if (n < 2 || !window.front().has_semantics()) return report;

  std::vector<cv::Mat> gray;
  for (const PredictedFrame& f : window) gray.push_back(gray_image(f, w, h));
  const cv::Ptr<cv::DISOpticalFlow> flow = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_MEDIUM);
  std::vector<cv::Mat> forward(n - 1), backward(n - 1);
  for (size_t t = 0; t + 1 < n; ++t) {
    flow->calc(gray[t], gray[t + 1], forward[t]);
    flow->calc(gray[t + 1], gray[t], backward[t]);
  }
  const double scale = mean_distance(window);
  if (!(scale > 0)) return report;

  std::vector<cv::Mat> labels(n);  // per frame, its object regions
  std::vector<int> label_count(n, 0);
  for (size_t t = 0; t < n; ++t)
    label_count[t] = fusion::object_regions(movable_pixels(window[t], w, h), &window[t].local_points[2], 3, labels[t]);
  const cv::Mat& regions = labels[0];
  std::vector<int> area(label_count[0], 0);
  for (size_t p = 0; p < pixels; ++p) ++area[regions.at<int>(static_cast<int>(p))];

  for (int r = 1; r < label_count[0]; ++r) {
    if (area[r] < o.min_pixels) continue;
    ++report.instances;
    std::vector<Track> tracks;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (regions.at<int>(y, x) == r) tracks.push_back({float(x), float(y)});
    std::vector<std::vector<Track>> at_frame{tracks};  // the tracks' positions in every frame
    int moving_steps = 0;
    for (size_t t = 0; t + 1 < n; ++t) {
      std::vector<Track> next = at_frame.back();
      std::vector<double> moved[3];  // per axis, the 3D step of each track alive in both frames
      for (Track& k : next) {
        if (!k.alive) continue;
        const int p0 = pixel_at(k.x, k.y, w, h);
        const cv::Vec2f f = forward[t].at<cv::Vec2f>(p0 / w, p0 % w);
        const float x1 = k.x + f[0], y1 = k.y + f[1];
        const int p1 = pixel_at(x1, y1, w, h);
        if (p1 < 0) {
          k.alive = false;
          continue;
        }
        const cv::Vec2f b = backward[t].at<cv::Vec2f>(p1 / w, p1 % w);
        if (std::hypot(x1 + b[0] - k.x, y1 + b[1] - k.y) > o.max_flow_error + 0.1 * std::hypot(f[0], f[1])) {
          k.alive = false;
          continue;
        }
        Eigen::Vector3d a, c;
        if (world_point(window[t], p0, a) && world_point(window[t + 1], p1, c))
          for (int i = 0; i < 3; ++i) moved[i].push_back(c[i] - a[i]);
        k.x = x1;
        k.y = y1;
      }
      // The median step, not the mean point's: a track that slides off the object's edge onto the
      // background behind it jumps by metres and would make a parked car move.
      if (!moved[0].empty() && median_norm(moved) > o.threshold * scale) ++moving_steps;
      at_frame.push_back(std::move(next));
    }
    if (moving_steps < o.min_moving_steps) continue;
    ++report.dynamic;
    for (size_t t = 0; t < n; ++t) {
      cv::Mat hits = cv::Mat::zeros(h, w, CV_8U);
      for (const Track& k : at_frame[t])
        if (k.alive) {
          const int p = pixel_at(k.x, k.y, w, h);
          if (p >= 0) hits.data[p] = 255;
        }
      // The frame's own object regions that the tracks land in make the mask: the segmenter's outline,
      // not the flow's spread of the first frame's pixels.
      std::vector<int> landed(label_count[t], 0), size(label_count[t], 0);
      for (size_t p = 0; p < pixels; ++p) {
        const int l = labels[t].at<int>(static_cast<int>(p));
        ++size[l];
        if (hits.data[p]) ++landed[l];
      }
      for (size_t p = 0; p < pixels; ++p) {
        const int l = labels[t].at<int>(static_cast<int>(p));
        if (l > 0 && landed[l] * 4 >= size[l]) window[t].motion[p] = 1.0f;
      }
    }
  }
  return report;
}

}  // namespace lfg::teach
