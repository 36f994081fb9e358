#pragma once
// Real data for `lfg4d train`, beside the synthetic world and teacher files (samples.h):
//  - CamVid: windows of consecutive labelled frames; semantics of every frame that has a label
//    (observed, and future frames the run still covers), partial labels for sign-or-light. No
//    geometry targets.
//  - Videos: windows of unlabelled real clips for the photometric loss (photometric_loss.h),
//    every k-th frame with k drawn per window; the last part of each clip is held out. A clip with
//    a calib.txt beside its frames gives its windows the camera's focal length (TrainSample::focal).
// Training windows are cut as window_view.h says (a random size centred on the principal point, a
// random horizontal flip) and get the student's photometric augmentation; validation windows the
// centre crop `predict` uses. A sample is a pure function of the config and its index.
#include <memory>

#include "recon/train/samples.h"

namespace lfg::train {

// Throws lfg::Error naming the folder (the clip) when it has too few frames for one window.
std::unique_ptr<SampleSource> make_camvid_source(const TrainConfig& config);
std::unique_ptr<SampleSource> make_video_source(const TrainConfig& config);

}  // namespace lfg::train
