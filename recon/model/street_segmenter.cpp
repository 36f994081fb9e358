// The LibTorch side of StreetSegmenter (see street_segmenter.h).
#include "recon/model/street_segmenter.h"

#include <cstring>

#include "recon/error.h"
#include "recon/model/espnetv2.h"
#include "recon/model/net.h"

namespace lfg {
namespace F = torch::nn::functional;

namespace {

constexpr int kSizeMultiple = 16;  // four stride-2 levels

NpyArray to_npy(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat).contiguous();
  NpyArray a{npy_dtype<float>(), c.sizes().vec(), {}};
  a.data.resize(static_cast<size_t>(c.numel()) * sizeof(float));
  if (!a.data.empty()) std::memcpy(a.data.data(), c.data_ptr<float>(), a.data.size());
  return a;
}

}  // namespace

void check_segmenter_size(InputSize size, const std::string& what) {
  if (size.width <= 0 || size.height <= 0 || size.width % kSizeMultiple || size.height % kSizeMultiple)
    throw file_error(what, "input size " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                               " is not a positive multiple of 16 in both axes (ESPNetv2 halves it four times)");
}

struct StreetSegmenter::Impl {
  std::string path;
  mutable espnet::EspNetV2 net{nullptr};  // forward() is not const in LibTorch

  espnet::Outputs forward(const torch::Tensor& rgb) const {
    try {
      return net->forward(espnet::EspNetV2Impl::normalise(rgb));
    } catch (const c10::Error& e) {
      throw file_error(path, "fails on an input of " + std::to_string(rgb.size(3)) + "x" + std::to_string(rgb.size(2)) +
                                 ": " + net::torch_message(e));
    }
  }
};

StreetSegmenter::StreetSegmenter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StreetSegmenter::StreetSegmenter(StreetSegmenter&&) noexcept = default;
StreetSegmenter& StreetSegmenter::operator=(StreetSegmenter&&) noexcept = default;
StreetSegmenter::~StreetSegmenter() = default;

StreetSegmenter StreetSegmenter::load(const std::filesystem::path& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path.string();
  impl->net = espnet::load_espnetv2(path);
  return StreetSegmenter(std::move(impl));
}

const std::string& StreetSegmenter::path() const { return impl_->path; }

StreetSegmentation StreetSegmenter::segment(const cv::Mat& rgb, InputSize size) const {
  if (rgb.empty() || rgb.type() != CV_8UC3) throw file_error(impl_->path, "segment takes an 8-bit RGB frame");
  check_segmenter_size(size, impl_->path);
  const cv::Mat input = resize_for_network(rgb, size).clone();  // clone: continuous rows for from_blob
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::from_blob(input.data, {1, size.height, size.width, 3}, torch::kUInt8)
                              .permute({0, 3, 1, 2})
                              .to(torch::kFloat)
                              .div(255.0);
  const torch::Tensor logits = impl_->forward(x).logits;
  StreetSegmentation out;
  out.width = size.width;
  out.height = size.height;
  const torch::Tensor flat = logits[0].contiguous();
  out.logits.assign(flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
  torch::Tensor at_frame = flat;
  if (rgb.cols != size.width || rgb.rows != size.height)
    at_frame = F::interpolate(logits, F::InterpolateFuncOptions()
                                          .size(std::vector<int64_t>{rgb.rows, rgb.cols})
                                          .mode(torch::kBilinear)
                                          .align_corners(false))[0]
                   .contiguous();
  out.classes = lfg_class_map(at_frame.data_ptr<float>(), rgb.cols, rgb.rows);
  return out;
}

std::vector<float> StreetSegmenter::probabilities(const cv::Mat& rgb, int width, int height) {
  if (rgb.empty() || rgb.type() != CV_8UC3) throw file_error(impl_->path, "segment takes an 8-bit RGB frame");
  const cv::Mat input = resize_for_network(rgb, kStreetTeacherSize).clone();  // continuous rows for from_blob
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::from_blob(input.data, {1, input.rows, input.cols, 3}, torch::kUInt8)
                              .permute({0, 3, 1, 2})
                              .to(torch::kFloat)
                              .div(255.0);
  const torch::Tensor p20 = torch::softmax(impl_->forward(x).logits, 1);  // [1, 20, h, w]
  // Merging probabilities (not logits) keeps a merged class as likely as its parts together.
  torch::Tensor merge = torch::zeros({kNumClasses, kCityscapesClasses});
  for (int id = 0; id < kCityscapesClasses; ++id) merge[static_cast<int>(cityscapes_to_lfg(id))][id] = 1;
  torch::Tensor p7 = torch::einsum("kc,bchw->bkhw", {merge, p20});
  if (p7.size(2) != height || p7.size(3) != width)
    p7 = F::interpolate(p7, F::InterpolateFuncOptions()
                                .size(std::vector<int64_t>{height, width})
                                .mode(torch::kBilinear)
                                .align_corners(false));
  const torch::Tensor hwc = p7[0].permute({1, 2, 0}).contiguous();  // H, W, 7
  return std::vector<float>(hwc.data_ptr<float>(), hwc.data_ptr<float>() + hwc.numel());
}

std::map<std::string, NpyArray> StreetSegmenter::run_arrays(const NpyArray& images) const {
  if (images.shape.size() != 4 || images.shape[1] != 3)
    throw file_error(impl_->path, "run_arrays takes images [B, 3, H, W]");
  check_segmenter_size({static_cast<int>(images.shape[3]), static_cast<int>(images.shape[2])}, impl_->path);
  std::vector<float> values = images.values<float>();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::from_blob(values.data(), images.shape, torch::kFloat);
  const espnet::Outputs out = impl_->forward(x);
  return {{"logits", to_npy(out.logits)},
          {"level1", to_npy(out.levels.level1)},
          {"level2", to_npy(out.levels.level2)},
          {"level3", to_npy(out.levels.level3)},
          {"level4", to_npy(out.levels.level4)}};
}

}  // namespace lfg
