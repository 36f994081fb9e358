#pragma once
// Saving and loading predictions and ground truth as .npz (numpy.load opens them). The array names,
// dtypes and shapes are documented in docs/data-files.md.
#include <filesystem>

#include "recon/prediction.h"

namespace lfg {

inline constexpr int kPredictionFormatVersion = 1;

// half_maps stores the float maps (local_points, depth, points, conf, motion, semantics) as float16
// ('<f2', half the bytes; about 3 significant digits, finite up to 65504), the rest as float32. Every
// reader converts them back to float32 on load.
void save_prediction(const Prediction& prediction, const std::filesystem::path& path, bool half_maps = false);
// Throws lfg::Error naming the file and the missing or malformed array.
Prediction load_prediction(const std::filesystem::path& path);

}  // namespace lfg
