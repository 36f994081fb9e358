#include "recon/model/segmenter.h"

#include <torch/script.h>
#include <torch/torch.h>

#include <sstream>

#include "recon/error.h"
#include "recon/semantics.h"

namespace lfg {

struct Segmenter::Impl {
  std::filesystem::path path;
  mutable torch::jit::Module module;
};

Segmenter Segmenter::load(const std::filesystem::path& path) {
  Segmenter s;
  s.impl_ = std::make_shared<Impl>();
  s.impl_->path = path;
  try {
    s.impl_->module = torch::jit::load(path.string(), torch::kCPU);
  } catch (const c10::Error&) {
    throw file_error(path.string(), "is not a TorchScript module (torch.jit.script or trace, then save)");
  }
  s.impl_->module.eval();
  return s;
}

std::vector<float> Segmenter::probabilities(const std::vector<uint8_t>& rgb, int width, int height) const {
  if (rgb.size() != static_cast<size_t>(width) * height * 3) throw Error("Segmenter: image of another size than stated");
  torch::NoGradGuard no_grad;
  const torch::Tensor input =
      torch::from_blob(const_cast<uint8_t*>(rgb.data()), {1, height, width, 3}, torch::kUInt8)
          .permute({0, 3, 1, 2})
          .to(torch::kFloat)
          .div(255.0)
          .contiguous();
  torch::Tensor logits;
  try {
    const c10::IValue out = impl_->module.forward({input});
    if (!out.isTensor()) throw file_error(impl_->path.string(), "returns no tensor; expected [1, 7, h, w] logits");
    logits = out.toTensor().to(torch::kFloat);
  } catch (const c10::Error& e) {
    throw file_error(impl_->path.string(), "fails on a [1, 3, " + std::to_string(height) + ", " + std::to_string(width) +
                                               "] frame: " + std::string(e.what_without_backtrace()).substr(0, 200));
  }
  if (logits.dim() != 4 || logits.size(0) != 1 || logits.size(1) != kNumClasses) {
    std::ostringstream shape;
    shape << logits.sizes();
    throw file_error(impl_->path.string(), "returns " + shape.str() + "; expected [1, 7, h, w] logits in LFG's class order");
  }
  if (logits.size(2) != height || logits.size(3) != width)
    logits = torch::nn::functional::interpolate(
        logits, torch::nn::functional::InterpolateFuncOptions()
                    .size(std::vector<int64_t>{height, width})
                    .mode(torch::kBilinear)
                    .align_corners(false));
  const torch::Tensor p = torch::softmax(logits, 1)[0].permute({1, 2, 0}).contiguous();  // H, W, 7
  return std::vector<float>(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
}

}  // namespace lfg
