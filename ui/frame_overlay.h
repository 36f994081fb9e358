#pragma once
// The frame panel's picture: the input frame at the cursor with one of the prediction's per-pixel maps
// blended over it (semantic classes, motion, depth, confidence). Plain OpenCV, no GL.
#include <opencv2/core.hpp>
#include <vector>

#include "recon/prediction.h"
#include "recon/scene.h"
#include "ui/view_settings.h"

namespace lfg::ui {

// The prediction's frame behind scene camera CAM (same frame index and kind; for a predicted frame,
// the same window), or nullptr.
const PredictedFrame* find_predicted_frame(const Prediction& prediction, const SceneCamera& cam);
// The same as an index into FRAMES (a prediction's, or a prediction file's frame list), or -1.
int predicted_frame_index(const std::vector<PredictedFrame>& frames, const SceneCamera& cam);

// RGB (CV_8UC3) picture of CAM's image with OVERLAY from FRAME (a W x H prediction) blended at half
// opacity, at the image's size. Without an image, the overlay alone at the prediction's size; without
// either, an empty Mat.
cv::Mat frame_picture(const SceneCamera& cam, const PredictedFrame* frame, int width, int height, FrameOverlay overlay);

}  // namespace lfg::ui
