#include "recon/pose/feature_tracks.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "recon/error.h"

namespace lfg::pose {

int Track::length() const {
  int n = 0;
  for (bool s : seen) n += s;
  return n;
}

std::vector<Track> track_features(const std::vector<cv::Mat>& gray, const cv::Mat& mask, const TrackOptions& o) {
  if (gray.size() < 2) return {};
  for (const cv::Mat& g : gray)
    if (g.type() != CV_8UC1 || g.size() != gray[0].size()) throw Error("track_features: frames must be 8-bit gray of one size");
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(gray[0], corners, o.max_corners, o.corner_quality, o.min_distance, mask);
  if (corners.empty()) return {};
  cv::cornerSubPix(gray[0], corners, cv::Size(3, 3), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 20, 0.01));

  const size_t frames = gray.size();
  std::vector<Track> tracks(corners.size());
  std::vector<int> alive(corners.size());
  for (size_t i = 0; i < corners.size(); ++i) {
    tracks[i].pixel.assign(frames, Eigen::Vector2d::Zero());
    tracks[i].seen.assign(frames, false);
    tracks[i].pixel[0] = {corners[i].x, corners[i].y};
    tracks[i].seen[0] = true;
    alive[i] = static_cast<int>(i);
  }
  const cv::Size window(o.window, o.window);
  const cv::TermCriteria stop(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01);
  std::vector<cv::Point2f> from = corners;
  for (size_t f = 1; f < frames && !alive.empty(); ++f) {
    std::vector<cv::Point2f> to, back;
    std::vector<uint8_t> ok_fwd, ok_bwd;
    std::vector<float> err;
    cv::calcOpticalFlowPyrLK(gray[f - 1], gray[f], from, to, ok_fwd, err, window, o.pyramid_levels, stop);
    cv::calcOpticalFlowPyrLK(gray[f], gray[f - 1], to, back, ok_bwd, err, window, o.pyramid_levels, stop);
    std::vector<int> still;
    std::vector<cv::Point2f> next;
    for (size_t k = 0; k < alive.size(); ++k) {
      const cv::Point2f d = back[k] - from[k];
      const bool inside = to[k].x >= 0 && to[k].y >= 0 && to[k].x <= gray[f].cols - 1 && to[k].y <= gray[f].rows - 1;
      if (!ok_fwd[k] || !ok_bwd[k] || !inside || d.dot(d) > o.max_forward_backward * o.max_forward_backward) continue;
      Track& t = tracks[alive[k]];
      t.pixel[f] = {to[k].x, to[k].y};
      t.seen[f] = true;
      still.push_back(alive[k]);
      next.push_back(to[k]);
    }
    alive.swap(still);
    from.swap(next);
  }
  std::vector<Track> out;
  for (Track& t : tracks)
    if (t.length() >= 2) out.push_back(std::move(t));
  return out;
}

}  // namespace lfg::pose
