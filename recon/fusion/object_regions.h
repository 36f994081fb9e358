#pragma once
// The objects of one frame as the segmentation draws them: connected regions of a candidate mask (its
// vehicle and person pixels), cut where the depth jumps, so a parked car behind a driving one is
// another object even where the two touch in the image. Fusion's geometric motion (geometric_motion.h)
// and the teacher's motion pseudo-labels (recon/teach/motion_labels.h) both start from them.
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace lfg::fusion {

// CANDIDATES: CV_8U, non-zero = candidate. DEPTH: W*H values, pixel i at depth[i * stride]. Neighbours
// whose depths differ by more than DEPTH_JUMP of the nearer one are cut apart. Fills LABELS (CV_32S,
// 0 = none) and returns the label count including 0.
int object_regions(const cv::Mat& candidates, const float* depth, size_t stride, cv::Mat& labels, float depth_jump = 0.05f);

// The objects of a frame that can move: object_regions of its vehicle and person pixels (CLASSES: W*H
// SemanticClass values) that have a finite positive DEPTH (W*H), of MIN_PIXELS or more, each as its
// sorted row-major pixel indices.
std::vector<std::vector<uint32_t>> movable_regions(const uint8_t* classes, const float* depth, int width, int height,
                                                   float depth_jump, int min_pixels);

}  // namespace lfg::fusion
