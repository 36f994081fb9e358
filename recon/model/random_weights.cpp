#include "recon/model/random_weights.h"

#include <cmath>

namespace lfg {
namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// splitmix64: fast, seedable, good enough for initial weights.
struct Random {
  uint64_t state;
  double uniform() {  // in [-1, 1)
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * (2.0 / 9007199254740992.0) - 1.0;
  }
};

}  // namespace

void write_random_weights(const std::filesystem::path& path, const ModelConfig& config, uint64_t seed,
                          TensorDtype stored) {
  const auto tensors = expected_tensors(config);
  std::vector<TensorDeclaration> declarations;
  for (const auto& [name, shape] : tensors) declarations.push_back({name, shape, stored});
  Random random{seed * 0x2545f4914f6cdd1dull + 1};
  const double sqrt3 = std::sqrt(3.0);  // uniform [-a, a] has std a / sqrt(3)
  write_safetensors(path, declarations, {{"format", "pt"}, {"config", config.to_json()}, {"model", "random"}},
                    [&](size_t i, float* out) {
                      const std::string& name = tensors[i].first;
                      const Shape& shape = tensors[i].second;
                      const size_t n = static_cast<size_t>(shape_count(shape));
                      auto fill_uniform = [&](double mean, double std) {
                        for (size_t k = 0; k < n; ++k) out[k] = static_cast<float>(mean + std * sqrt3 * random.uniform());
                      };
                      if (name == "image_mean" || name == "image_std") {
                        const float mean[3] = {0.485f, 0.456f, 0.406f}, std[3] = {0.229f, 0.224f, 0.225f};
                        for (int k = 0; k < 3; ++k) out[k] = name == "image_mean" ? mean[k] : std[k];
                      } else if (ends_with(name, ".running_var")) {
                        fill_uniform(1.0, 0.0);  // BatchNorm (the street encoder): unit variance, zero mean
                      } else if (ends_with(name, ".running_mean") || ends_with(name, ".num_batches_tracked")) {
                        fill_uniform(0.0, 0.0);
                      } else if (ends_with(name, ".gamma")) {
                        fill_uniform(0.1, 0.0);
                      } else if (ends_with(name, "_scale")) {
                        fill_uniform(1.0, 0.0);
                      } else if (ends_with(name, ".bias")) {
                        fill_uniform(0.0, 0.0);
                      } else if (ends_with(name, ".weight") && shape.size() == 1) {
                        fill_uniform(1.0, 0.0);  // LayerNorm
                      } else if (ends_with(name, ".weight")) {
                        const double fan_in = static_cast<double>(n) / static_cast<double>(shape[0]);
                        const double gain = name.find("_head.proj") != std::string::npos ? 0.5 : 1.0;
                        fill_uniform(0.0, gain / std::sqrt(fan_in));
                      } else {
                        fill_uniform(0.0, 0.5);  // tokens, pos-embed, AR tables
                      }
                    });
}

}  // namespace lfg
