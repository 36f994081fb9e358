#pragma once
// The photometric score of a scene without ground truth (`lfg4d eval --scene DIR --photometric`):
// draws the scene through each observed camera at its frame's time, as `lfg4d render --camera frame:K`
// does, and scores the picture against the frame that camera saw (recon/metrics/frame_agreement.h).
// Needs a current GL context (render/gl_context.h).
#include <string>

#include "recon/metrics/frame_agreement.h"
#include "recon/scene.h"
#include "splat/gaussian.h"

namespace lfg::render {

// One entry per observed frame with an image (its first window's camera), in frame order: the held-out
// frames only when the scene holds any out (fusion::FuseOptions::hold_out_every), else every frame.
// The reference's "previous frame" is the previous observed frame, held out or not. Throws lfg::Error
// naming SOURCE when the scene has no observed frame with an image.
//
// FIGURE (may be null) receives an RGB8 picture of the report's worst frames (report.worst, lowest
// PSNR first), one row each under a 16-pixel caption "frame K  PSNR x dB  coverage c": the frame, the
// scene drawn through its camera (uncovered pixels black), and |drawn - frame| in magma (uncovered
// pixels at the frame's mean colour, as scored: black = agreement, bright = 128 levels or more).
inline constexpr int kFigureCaptionHeight = 16;
// SPLATS are the scene's (pipeline/pipeline.h makes them).
metrics::PhotometricReport scene_frame_agreement(const Scene4D& scene, const splat::GaussianScene& splats,
                                                 const std::string& source, cv::Mat* figure = nullptr);

}  // namespace lfg::render
