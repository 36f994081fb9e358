#pragma once
// Saving and loading predictions and ground truth as .npz (numpy.load opens them). The array names,
// dtypes and shapes are documented in docs/data-files.md.
#include <filesystem>
#include <string>
#include <vector>

#include "recon/npz.h"

#include "recon/prediction.h"

namespace lfg {

inline constexpr int kPredictionFormatVersion = 1;

// half_maps stores the float maps (local_points, depth, points, conf, motion, semantics) as float16
// ('<f2', half the bytes; about 3 significant digits, finite up to 65504), the rest as float32. Every
// reader converts them back to float32 on load.
void save_prediction(const Prediction& prediction, const std::filesystem::path& path, bool half_maps = false);
// Throws lfg::Error naming the file and the missing or malformed array.
Prediction load_prediction(const std::filesystem::path& path);

// For readers of a prediction file (load_prediction, PredictionFrames): the prediction without its maps
// from its archive's small arrays (format, meta, camera_poses, intrinsics, window, frame_index,
// predicted_from, time, is_future) and the shape of local_points, which gives W and H; each frame's
// maps empty. Throws lfg::Error naming FILE.
Prediction read_prediction_header(const NpzArchive& npz, const std::string& file);
// A frame's semantics from its class labels (segmentation, written for ground truth), one-hot.
void one_hot_semantics(const uint8_t* labels, size_t pixels, std::vector<float>& semantics, const std::string& file);

}  // namespace lfg
