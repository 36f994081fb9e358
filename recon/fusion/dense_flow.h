#pragma once
// Dense optical flow between two neighbouring frames: OpenCV's DIS (medium preset), checked forward
// and backward, so the pixels whose flow slips (occlusions, the edges of moving things, blank
// surfaces) are known and left out. Fusion's geometric motion compares it with the static world's
// flow (rigid_flow.h).
#include <opencv2/core.hpp>

namespace lfg::fusion {

struct FlowField {
  cv::Mat flow;   // CV_32FC2: pixel (x, y) of the first frame is seen at (x, y) + flow in the second
  cv::Mat valid;  // CV_8U, 1 where the backward flow returns to the pixel
};

// GRAY0, GRAY1: 8-bit grey frames of one size (recon/gray_image.h). A pixel is valid when the backward
// flow from where it lands misses it by at most MAX_ERROR px plus a tenth of its flow (fast things'
// flow is less exact).
FlowField dense_flow(const cv::Mat& gray0, const cv::Mat& gray1, float max_error = 1.0f);

// The same flow with a guess of it: GUIDE (CV_32FC2, the size of the frames) is where each pixel of
// the first frame would land in the second if the world stood still (rigid_flow.h at the pixel's
// depth). The second frame is warped back along the guide, DIS measures only what is left, and the
// flow is the guide composed with that remainder. Why: a near parked car streams past at tens of
// pixels a frame, farther than DIS's coarse-to-fine search follows a blank car body (synthetic clip
// of seed 3: DIS alone is 8-32 px off on the two parked cars the camera passes, against 0.2-1 px on
// the rest of the static world), so the near static world read as moving; along the guide it moves
// by the guide's error only. Pixels whose guide leaves the second frame are not valid.
FlowField guided_flow(const cv::Mat& gray0, const cv::Mat& gray1, const cv::Mat& guide, float max_error = 1.0f);

}  // namespace lfg::fusion
