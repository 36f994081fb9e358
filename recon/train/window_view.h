#pragma once
// How a real training window (CamVid, video) is cut from its frames: a rectangle of the network's
// aspect, scaled to the network's size, maybe mirrored. Training windows get a random size, 60-100 %
// of the largest crop, centred on the camera's principal point as far as the frame allows (the
// frame's centre when the clip does not state its camera); validation windows the centre crop
// `predict` uses.
//
// Centred because the rays term (pinhole_loss.h) and the photometric warp (photometric_loss.h) take
// the principal point at the centre of the network's image. The first street stages placed the crop
// anywhere in the frame, which moved the principal point by up to a fifth of the frame's width:
// 120 px at kitti-seq1's focal length, a camera turned 14 degrees that the student was then taught
// it did not have.
#include <opencv2/core.hpp>
#include <random>

#include "recon/network_view.h"
#include "recon/prediction.h"

namespace lfg::train {

inline constexpr double kMinCropScale = 0.6;

struct WindowView {
  NetworkView view;
  bool flip = false;
};

// CAMERA in source pixels; invalid: unknown.
WindowView random_window_view(int source_width, int source_height, int width, int height, const Intrinsics& camera,
                              std::mt19937_64& rng);
WindowView centre_window_view(int source_width, int source_height, int width, int height);

cv::Mat view_image(const WindowView& v, const cv::Mat& rgb);
cv::Mat view_labels(const WindowView& v, const cv::Mat& labels);  // nearest neighbour, no label blended

}  // namespace lfg::train
