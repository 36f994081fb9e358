#pragma once
// Saving and loading predictions and ground truth as .npz (numpy.load opens them). The array names,
// dtypes and shapes are documented in the README ("Data files").
#include <filesystem>

#include "recon/prediction.h"

namespace lfg {

inline constexpr int kPredictionFormatVersion = 1;

void save_prediction(const Prediction& prediction, const std::filesystem::path& path);
// Throws lfg::Error naming the file and the missing or malformed array.
Prediction load_prediction(const std::filesystem::path& path);

}  // namespace lfg
