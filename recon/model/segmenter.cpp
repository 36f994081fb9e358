#include "recon/model/segmenter.h"

#include <torch/script.h>
#include <torch/torch.h>

#include <cctype>
#include <sstream>

#include "recon/error.h"
#include "recon/model/net.h"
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
  } catch (const std::exception&) {  // c10::Error, or a JIT error from a damaged archive
    throw file_error(path.string(), "is not a TorchScript module (torch.jit.script or trace, then save)");
  }
  s.impl_->module.eval();
  return s;
}

namespace {

// One line of what a module's failure says: TorchScript's JITException carries the script's
// traceback (dozens of lines) with the error itself last; c10::Error its message first.
std::string failure_line(const std::exception& e) {
  if (const auto* c10_error = dynamic_cast<const c10::Error*>(&e)) return net::torch_message(*c10_error);
  std::string text = e.what();
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  return printable_excerpt(text.substr(text.find_last_of('\n') + 1), 200);
}

}  // namespace

std::vector<float> Segmenter::probabilities(const cv::Mat& image, int width, int height) {
  const std::string where = impl_->path.string();
  if (image.empty() || image.type() != CV_8UC3) throw file_error(where, "segments 8-bit RGB frames only");
  const cv::Mat rgb = image.isContinuous() ? image : image.clone();
  torch::NoGradGuard no_grad;
  const torch::Tensor input =
      torch::from_blob(rgb.data, {1, rgb.rows, rgb.cols, 3}, torch::kUInt8)
          .permute({0, 3, 1, 2})
          .to(torch::kFloat)
          .div(255.0)
          .contiguous();
  torch::Tensor logits;
  try {
    const c10::IValue out = impl_->module.forward({input});
    if (!out.isTensor()) throw file_error(where, "returns no tensor; expected [1, 7, h, w] logits");
    logits = out.toTensor().to(torch::kFloat);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // c10::Error, or a JITException raised by the script
    throw file_error(where, "fails on a [1, 3, " + std::to_string(rgb.rows) + ", " + std::to_string(rgb.cols) +
                                "] frame: " + failure_line(e));
  }
  if (logits.dim() != 4 || logits.size(0) != 1 || logits.size(1) != kNumClasses || logits.size(2) < 1 ||
      logits.size(3) < 1) {
    std::ostringstream shape;
    shape << logits.sizes();
    throw file_error(where, "returns " + shape.str() + "; expected [1, 7, h, w] logits (h, w >= 1) in LFG's class order");
  }
  // A NaN logit is a NaN probability for every class of its pixel, and NaN semantics in the teacher
  // files would make the student NaN.
  if (!torch::isfinite(logits).all().item<bool>())
    throw file_error(where, "returns NaN or infinite logits on a " + std::to_string(rgb.cols) + "x" +
                                std::to_string(rgb.rows) + " frame");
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
