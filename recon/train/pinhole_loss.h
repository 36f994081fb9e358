#pragma once
// INTERNAL (includes torch): keeps the student's cameras pinholes on frames that have no geometry
// teacher (CamVid, real video). pi3's point maps describe the camera only implicitly, through the
// direction of each pixel's point; on synthetic frames the point loss keeps those directions right,
// but on real frames nothing else does, and the student drifted into rays that ignore the image:
// lfg-street-2 on kitti-seq1 and the highway gives every pixel y/z between 0.25 and 1.1 (all of it
// looking down at the road) and x/z within +-0.15, against +-0.8 / +-0.5 on synthetic frames. Depth
// along such rays has no meaning, and the photometric loss warps through them.
//
// The target is the pinhole with its principal point at the image centre (`predict` centre-crops)
// and the clip's own focal length where the clip states it (a KITTI calib.txt), else the one the
// point map itself implies (photometric_loss.h implied_focal), kept between a 90 and a 25 degree
// horizontal field of view, the range of dash and phone cameras. The implied focal alone drifts:
// lfg-street-3 implies 282 px on kitti-seq1, whose camera has 489 px at the network's view. The
// loss is the mean L1 distance of each pixel's x/z, y/z to that pinhole's (u - cx)/f, (v - cy)/f.
#include <torch/types.h>

namespace lfg::train {

// Focal length bounds in image widths: 0.5 w is a 90 degree horizontal field of view, 2.25 w 25.
inline constexpr double kPinholeMinFocal = 0.5, kPinholeMaxFocal = 2.25;

// local_points [B,F,H,W,3] camera-frame points, known_focal [B] the clip's focal length in pixels
// of these frames (0 where unknown; undefined: unknown everywhere) -> per-frame loss [B,F] (0 for an
// exact centred pinhole of the known focal length, or of one within the bounds where it is unknown).
torch::Tensor pinhole_loss(const torch::Tensor& local_points, const torch::Tensor& known_focal = {});

}  // namespace lfg::train
