#pragma once
// Paper-style qualitative figures (CPU, OpenCV; no GL): one row per frame of a window, columns RGB,
// depth, semantics and motion of the prediction, then the same maps of a reference (ground truth) when
// given. Observed rows are labelled blue; future rows red, with a dashed red outline around each cell,
// as in the LFG paper's figures.
#include <opencv2/core.hpp>
#include <vector>

#include "recon/clip.h"
#include "recon/prediction.h"

namespace lfg::render {

struct FigureOptions {
  int window = 0;        // which window's frames become the rows
  int cell_width = 320;  // pixels per cell (height follows the frames' aspect ratio)
};

// Returns CV_8UC3 RGB. CLIP (may be null) gives the RGB column when a frame carries no image; REF
// (may be null) adds its depth / semantics / motion columns for the frames it shares (by frame index).
// Throws lfg::Error when the window does not exist or a frame has no RGB from either source.
cv::Mat make_figure(const Prediction& pred, const Clip* clip, const Prediction* ref, const FigureOptions& options = {});

// The per-frame maps as RGB images of the prediction's size. Depth is turbo over inverse depth in
// [1/far, 1/near] (near bright red, far dark blue; invalid black); semantics use the class palette;
// motion and confidence use magma.
cv::Mat depth_image(const PredictedFrame& frame, int width, int height, float near_depth, float far_depth);
cv::Mat semantic_image(const PredictedFrame& frame, int width, int height);
cv::Mat motion_image(const PredictedFrame& frame, int width, int height);

// A rectangle of dashes (DASH px on, GAP px off) along the border of RECT.
void draw_dashed_rect(cv::Mat& image, const cv::Rect& rect, const cv::Scalar& color, int thickness, int dash = 10,
                      int gap = 6);

}  // namespace lfg::render
