#include "recon/model/lazy_predictor.h"

namespace lfg {

Predictor& LazyPredictor::get() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!loaded_) loaded_ = std::make_unique<Predictor>(Predictor::load(weights_));
  return *loaded_;
}

}  // namespace lfg
