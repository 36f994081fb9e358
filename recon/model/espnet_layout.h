#pragma once
// The tensor layout of ESPNetv2's encoder (width s = 2.0) without LibTorch: the structural constants
// the modules of recon/model/espnetv2.h are built from, and every parameter and buffer name and
// shape the encoder has. The street student (ModelConfig::ImageEncoder::EspNetV2) lists these under
// "encoder." in expected_tensors, so its checkpoints are checked, counted and randomly initialised
// like every other; tests/test_street_student.cpp checks this list against the modules.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "recon/model/safetensors.h"

namespace lfg::espnet {

// model/classification/espnetv2_config.py at s = 2.0: channels per level, EESP units after each
// level's downsampler, the receptive-field limit per level, 4 parallel branches everywhere.
inline constexpr int64_t kLevelChannels[4] = {32, 128, 256, 512};
inline constexpr int kLevel3Units = 3, kLevel4Units = 7;
inline constexpr int64_t kReceptiveLimit[4] = {13, 11, 9, 7};
inline constexpr int64_t kBranches = 4;
inline constexpr int64_t kImageChannels = 3;
inline constexpr int64_t kEncoderStride = 16;  // level 4 is 1/16 of the input; inputs are multiples of it

// Appends the encoder's tensors (the authors' base_net.* keys without "base_net.") under `prefix`.
void add_encoder_tensors(std::vector<std::pair<std::string, Shape>>& tensors, const std::string& prefix);

}  // namespace lfg::espnet
