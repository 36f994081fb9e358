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

}  // namespace lfg::fusion
