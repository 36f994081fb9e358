#include "recon/fusion/static_motion.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <vector>

#include "recon/semantics.h"

namespace lfg::fusion {
namespace {

bool is_static(uint8_t label) {
  const auto c = static_cast<SemanticClass>(label);
  return c == SemanticClass::Road || c == SemanticClass::Background || c == SemanticClass::TrafficSign ||
         c == SemanticClass::TrafficLight;
}

}  // namespace

bool solve_static_motion(const AlignedFrame& a, const Intrinsics& to, const FlowField& flow, const RoadPlane& plane,
                         Eigen::Matrix4f& from_to_to, const StaticMotionOptions& o) {
  if (a.labels.empty()) return false;
  std::vector<uint32_t> usable;
  for (uint32_t i = 0; i < a.pixels(); ++i)
    if (is_static(a.labels[i]) && flow.valid.data[i] && (a.labels[i] == 0 ? plane.valid() : a.keep[i] != 0)) usable.push_back(i);
  const size_t step = std::max<size_t>(1, usable.size() / std::max(o.max_points, 1));
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  const Intrinsics& k = a.intrinsics;
  for (size_t s = 0; s < usable.size(); s += step) {
    const uint32_t i = usable[s];
    const int x = static_cast<int>(i % a.width), y = static_cast<int>(i / a.width);
    const float z = a.labels[i] == static_cast<uint8_t>(SemanticClass::Road) ? plane_depth(plane, k, x, y) : a.depth[i];
    if (!(z > 0)) continue;
    const cv::Vec2f d = flow.flow.at<cv::Vec2f>(y, x);
    object.emplace_back(z * (x - k.cx) / k.fx, z * (y - k.cy) / k.fy, z);
    image.emplace_back(x + d[0], y + d[1]);
  }
  if (static_cast<int>(object.size()) < o.min_inliers) return false;
  // How many pixels a motion explains: RANSAC's answer is kept only where it explains more than the
  // refined cameras' (an iterative solve from a far guess may run off).
  auto agreeing = [&](const Eigen::Matrix4f& m) {
    int count = 0;
    for (size_t p = 0; p < object.size(); ++p) {
      const Eigen::Vector3f q = m.topLeftCorner<3, 3>() * Eigen::Vector3f(object[p].x, object[p].y, object[p].z) +
                                m.topRightCorner<3, 1>();
      if (!(q.z() > 0)) continue;
      const float du = to.fx * q.x() / q.z() + to.cx - image[p].x, dv = to.fy * q.y() / q.z() + to.cy - image[p].y;
      count += du * du + dv * dv <= o.inlier_px * o.inlier_px;
    }
    return count;
  };
  cv::Mat r, t, rvec;
  cv::eigen2cv(Eigen::Matrix3d(from_to_to.topLeftCorner<3, 3>().cast<double>()), r);
  cv::eigen2cv(Eigen::Vector3d(from_to_to.topRightCorner<3, 1>().cast<double>()), t);
  cv::Rodrigues(r, rvec);
  const cv::Matx33d camera(to.fx, 0, to.cx, 0, to.fy, to.cy, 0, 0, 1);
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, image, camera, cv::noArray(), rvec, t, true, 100, o.inlier_px, 0.99, inliers,
                          cv::SOLVEPNP_ITERATIVE) ||
      static_cast<int>(inliers.size()) < o.min_inliers)
    return false;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d re;
  Eigen::Vector3d te;
  cv::cv2eigen(r, re);
  cv::cv2eigen(t, te);
  Eigen::Matrix4f solved = Eigen::Matrix4f::Identity();
  solved.topLeftCorner<3, 3>() = re.cast<float>();
  solved.topRightCorner<3, 1>() = te.cast<float>();
  const int count = agreeing(solved);
  if (count < o.min_inliers || count <= agreeing(from_to_to)) return false;
  from_to_to = solved;
  return true;
}

}  // namespace lfg::fusion
