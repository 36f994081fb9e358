#pragma once
// The scene folder: what `lfg4d fuse` / `run` write and `render --scene`, `view` and the exports
// read back.
//   DIR/scene.json  format name and version, voxel size, flags, windows (placement, scale, fit
//                   residual, correspondences, segment), cameras (held_out: an observed frame kept
//                   out of the clouds; optional when loading), instances and dynamic frames (their
//                   metadata; counts index the arrays; each instance's track, recon/instance_track.h:
//                   first_frame, last_frame, track_length, duration, speed in world units and seconds,
//                   track [[x,y,z] per observed pose], written for readers and not read back)
//   DIR/scene.npz   the arrays (numpy.load opens it):
//     static_* and predicted_*: position [N,3] f4, color [N,3] u1, label [N] u1, confidence [N] f4,
//                               observations [N] u2, frame_count [N] u2
//     dynamic_*:  the same per point, all frames concatenated, plus instance [N] i4 and
//                 offsets [F+1] i8 (frame f owns points offsets[f]..offsets[f+1])
//     instance_*: the same per object-frame point, concatenated, with offsets [I+1] i8; poses:
//                 instance_pose [T,4,4] f4 (object to world), instance_time [T] f8,
//                 instance_frame_index [T] i4, instance_is_future [T] u1, instance_pose_offsets [I+1] i8,
//                 instance_predicted_from [T] i4: per instance its observed poses (-1), then the poses
//                 of predicted frames (DynamicInstance::predicted: is_future 1, the predicting window's
//                 last observed frame; optional when loading, older scenes have none)
//     camera_pose [K,4,4] f4 (camera to world), camera_intrinsics [K,4] f4 (fx fy cx cy),
//     camera_images [J,H,W,3] u1 and camera_image [K] i4 (row of camera_images, -1 when none),
//     camera_is_future [K] u1: the cameras are the observed and the predicted ones, by time, so the
//     camera path is the rows with 0 (each window's predicted cameras are its model's guesses; read
//     as part of the path they went back and forth, 99-128 of 220 steps on the highway clip). Written
//     for readers of the arrays alone; loading takes is_future from scene.json.
//     sky_rgba [H,W,4] u1: the sky map (recon/fusion/sky_map.h), when the frames saw sky; scene.json's
//     "sky" names its projection and axes (optional when loading, older scenes have none).
// Both files are written atomically, the arrays first, so a folder with a scene.json is complete.
#include <filesystem>

#include "recon/scene.h"

namespace lfg::fusion {

inline constexpr int kSceneFormatVersion = 1;

void save_scene(const Scene4D& scene, const std::filesystem::path& dir);
// Throws lfg::Error naming the file and what is missing, malformed or of another version.
Scene4D load_scene(const std::filesystem::path& dir);

}  // namespace lfg::fusion
