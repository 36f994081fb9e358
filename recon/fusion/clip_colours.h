#pragma once
// Colours for a prediction that carries no images: each frame takes the clip frame with the same
// source frame index (nearest time within half a sample interval when the indices differ), cut and
// resized to the prediction's size as the network saw it (prediction_network_view: the crop or pad
// recorded in the prediction's options). A predicted frame takes the clip frame it predicts, i.e. what the camera
// later saw at that pixel.
#include "recon/clip.h"
#include "recon/prediction.h"

namespace lfg::fusion {

// Returns how many frames still have no image (no matching clip frame). Throws lfg::Error naming the
// clip when its frames are not the size the prediction was made from.
int attach_clip_images(Prediction& prediction, const Clip& clip);

}  // namespace lfg::fusion
