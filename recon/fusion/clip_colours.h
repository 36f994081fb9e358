#pragma once
// Colours for a prediction that carries no images: each frame takes the clip frame with the same
// source frame index (nearest time within half a sample interval when the indices differ), resized
// to the prediction's size. A predicted frame takes the clip frame it predicts, i.e. what the camera
// later saw at that pixel.
#include "recon/clip.h"
#include "recon/prediction.h"

namespace lfg::fusion {

// Returns how many frames still have no image (no matching clip frame).
int attach_clip_images(Prediction& prediction, const Clip& clip);

}  // namespace lfg::fusion
