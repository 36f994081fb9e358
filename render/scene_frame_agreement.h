#pragma once
// The photometric score of a scene without ground truth (`lfg4d eval --scene DIR --photometric`):
// draws the scene through each observed camera at its frame's time, as `lfg4d render --camera frame:K`
// does, and scores the picture against the frame that camera saw (recon/metrics/frame_agreement.h).
// Needs a current GL context (render/gl_context.h).
#include <string>

#include "recon/metrics/frame_agreement.h"
#include "recon/scene.h"

namespace lfg::render {

// One entry per observed frame with an image (its first window's camera), in frame order: the held-out
// frames only when the scene holds any out (fusion::FuseOptions::hold_out_every), else every frame.
// The reference's "previous frame" is the previous observed frame, held out or not. Throws lfg::Error
// naming SOURCE when the scene has no observed frame with an image.
metrics::PhotometricReport scene_frame_agreement(const Scene4D& scene, const std::string& source);

}  // namespace lfg::render
