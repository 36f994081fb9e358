#pragma once
// A network loaded on first use and kept: the viewer's model and teacher segmenter, which a scene
// folder never needs and a clip needs once, however often clips are opened. T is lfg::Predictor or
// lfg::StreetSegmenter (anything with a static T::load(path)); torch-free, like their headers.
#include <filesystem>
#include <memory>
#include <mutex>

namespace lfg {

template <class T>
class LazyLoaded {
 public:
  explicit LazyLoaded(std::filesystem::path weights) : weights_(std::move(weights)) {}
  // Loads the weights on the first call (from any thread); throws lfg::Error naming the file, and
  // tries again on the next call.
  T& get() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!loaded_) loaded_ = std::make_unique<T>(T::load(weights_));
    return *loaded_;
  }

 private:
  std::filesystem::path weights_;
  std::mutex mutex_;
  std::unique_ptr<T> loaded_;
};

}  // namespace lfg
