#pragma once
// Small random-weight models for the model tests (dims 32, a block or two per stage).
#include <filesystem>

#include "recon/model/model_config.h"
#include "recon/model/random_weights.h"

namespace lfg::test {

inline ModelConfig tiny_config(bool lfg) {
  ModelConfig c;
  c.encoder = {32, 1, 2, 64};
  c.decoder = {32, 2, 2, 64};
  c.head_decoder = {32, 1, 2, 64};
  c.point_out = 32;
  c.camera_out = 16;
  if (lfg) {
    c.ar = {64, 1, 2, 96};
    c.ar_spatial_rows = 64;
    c.future_frames = 2;
    c.segmentation_classes = 7;
    c.motion_channels = 1;
  }
  return c;
}

inline std::filesystem::path write_tiny_model(const std::filesystem::path& path, bool lfg, uint64_t seed = 7) {
  write_random_weights(path, tiny_config(lfg), seed);
  return path;
}

}  // namespace lfg::test
