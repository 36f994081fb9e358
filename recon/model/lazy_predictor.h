#pragma once
// A Predictor loaded on first use and kept: the viewer's model, which a scene folder never needs and a
// clip needs once, however often clips are opened. Torch-free, like recon/model/predictor.h.
#include <filesystem>
#include <memory>
#include <mutex>

#include "recon/model/predictor.h"

namespace lfg {

class LazyPredictor {
 public:
  explicit LazyPredictor(std::filesystem::path weights) : weights_(std::move(weights)) {}
  // Loads the weights on the first call (from any thread); throws lfg::Error naming the file, and
  // tries again on the next call.
  Predictor& get();

 private:
  std::filesystem::path weights_;
  std::mutex mutex_;
  std::unique_ptr<Predictor> loaded_;
};

}  // namespace lfg
