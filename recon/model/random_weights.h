#pragma once
// Seeded random weights in the real checkpoint layout, for tests, benchmarks and trainer
// initialisation: Linear/Conv weights uniform with std 1/sqrt(fan_in) (0.5/sqrt(fan_in) for the
// dense heads), LayerNorm weights 1, biases 0, LayerScale 0.1, tokens and embeddings std 0.5,
// ImageNet mean/std buffers, BatchNorm statistics of zero mean and unit variance. Streams to disk, so the full 959 M-parameter pi3 never sits in memory.
#include <cstdint>
#include <filesystem>

#include "recon/model/model_config.h"

namespace lfg {

void write_random_weights(const std::filesystem::path& path, const ModelConfig& config, uint64_t seed = 1,
                          TensorDtype stored = TensorDtype::F32);

}  // namespace lfg
