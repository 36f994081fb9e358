// The LibTorch side of the Predictor (see predictor.h): loading, one window, raw arrays. The
// windowed loop over a clip and its cache live in clip_inference.cpp, which has no torch.
#include <spdlog/spdlog.h>

#include "recon/error.h"
#include "recon/model/net.h"
#include "recon/model/predictor.h"
#include "recon/model/runtime_info.h"
#include "recon/semantics.h"

namespace lfg {

struct Predictor::Impl {
  ModelInfo info;
  net::Pi3Net net{nullptr};
  Device device = Device::Cpu;
  bool bf16 = false;

  // Puts the network on `want_device` with the trunk in the requested precision. Leaving bf16 or a
  // GPU reloads the (memory-mapped, float32) weights rather than converting back.
  void configure(Device want_device, bool want_bf16) {
    if (want_device == device && want_bf16 == bf16) return;
    if (bf16 || device != Device::Cpu) {
      net = net::load_net(info.path);
      net->eval();
    }
    if (want_device != Device::Cpu) net->to(net::torch_device(want_device));
    if (want_bf16) net->set_compute_dtype(torch::kBFloat16);
    device = want_device;
    bf16 = want_bf16;
  }
};

Predictor::Predictor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Predictor::Predictor(Predictor&&) noexcept = default;
Predictor& Predictor::operator=(Predictor&&) noexcept = default;
Predictor::~Predictor() = default;

Predictor Predictor::load(const std::filesystem::path& path) {
  auto impl = std::make_unique<Impl>();
  impl->info.path = path.string();
  impl->net = net::load_net(path, &impl->info.config);
  impl->net->eval();
  impl->info.fingerprint = SafetensorsFile::open(path).fingerprint();
  return Predictor(std::move(impl));
}

const ModelInfo& Predictor::info() const { return impl_->info; }

namespace {

// The input size a checkpoint or an explicit option fixes, whatever the frames' aspect; 0x0 when
// pi3's size rule, which follows the frames, applies.
InputSize fixed_input_size(const ModelInfo& info, const PredictOptions& options) {
  const ModelConfig& c = info.config;
  if (options.size.width > 0 || options.size.height > 0) {
    const std::string asked = options.size.text();
    if (const std::string problem = patch_size_problem(options.size, c.patch); !problem.empty()) throw Error(problem);
    const InputSize trained{c.input_width, c.input_height};
    if (trained.width > 0 && !(options.size == trained) && !options.untrained_size)
      throw file_error(info.path, "was trained at " + std::to_string(trained.width) + "x" + std::to_string(trained.height) +
                                      " only; at " + asked + " its depth and semantics are not to be trusted. Leave out --size, "
                                      "or pass --untrained-size to run it anyway");
    return options.size;
  }
  if (c.input_width > 0 && c.input_height > 0) return {c.input_width, c.input_height};  // a trained small model
  return c.autoregressive() ? lfg_input_size() : InputSize{};
}

}  // namespace

InputSize Predictor::input_size(int width, int height, const PredictOptions& options) const {
  const InputSize fixed = fixed_input_size(impl_->info, options);
  return fixed.width > 0 ? fixed : pi3_input_size(width, height, impl_->info.config.patch);
}

NetworkView Predictor::network_view(int width, int height, const PredictOptions& options) const {
  const InputSize fixed = fixed_input_size(impl_->info, options);
  if (fixed.width > 0) return fit_network_view(width, height, fixed.width, fixed.height, options.aspect);
  const InputSize size = pi3_input_size(width, height, impl_->info.config.patch);
  return whole_frame_view(width, height, size.width, size.height);
}

int Predictor::future_frames(const PredictOptions& options) const {
  const ModelConfig& c = impl_->info.config;
  if (!c.autoregressive()) {
    if (options.future > 0)
      spdlog::warn("{}: a pi3 checkpoint without an AR transformer predicts no future frames (running with M=0)",
                   impl_->info.path);
    return 0;
  }
  const int m = options.future < 0 ? c.future_frames : options.future;
  return m;
}

namespace {

std::vector<float> to_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

NpyArray to_npy(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kCPU, torch::kFloat).contiguous();  // intermediates stay on the device
  NpyArray a{npy_dtype<float>(), std::vector<int64_t>(c.sizes().begin(), c.sizes().end()), {}};
  a.data.resize(static_cast<size_t>(c.numel()) * 4);
  if (!a.data.empty()) std::memcpy(a.data.data(), c.data_ptr<float>(), a.data.size());
  return a;
}

// The network's outputs on the CPU, where everything after the network runs.
net::NetOutputs on_cpu(net::NetOutputs o) {
  for (torch::Tensor* t : {&o.local_points, &o.conf, &o.camera_poses, &o.points, &o.segmentation, &o.motion})
    if (t->defined()) *t = t->to(torch::kCPU);
  return o;
}

}  // namespace

std::vector<PredictedFrame> Predictor::predict_window(const std::vector<cv::Mat>& frames, const PredictOptions& options) {
  if (frames.empty()) throw Error("predict_window: no frames");
  configure_torch_cpu(options.threads);
  fit_blas_threads_to_network(impl_->info.config.decoder.dim);
  impl_->configure(options.device, options.bf16_trunk());
  torch::InferenceMode inference;
  const NetworkView view = network_view(frames[0].cols, frames[0].rows, options);
  const InputSize size{view.width, view.height};
  const int n = static_cast<int>(frames.size()), m = future_frames(options);
  const int64_t h = size.height, w = size.width, hw = h * w;
  const ModelConfig& c = impl_->info.config;
  if (m > 0 && n + m - 1 > c.ar_max_frames)
    throw Error(impl_->info.path + ": the AR transformer's temporal table holds " + std::to_string(c.ar_max_frames) +
                " frames; " + std::to_string(n) + " observed + " + std::to_string(m) + " future needs " +
                std::to_string(n + m - 1));

  std::vector<cv::Mat> resized;
  torch::Tensor images = torch::empty({1, n, 3, h, w});
  for (int i = 0; i < n; ++i) {
    if (frames[i].type() != CV_8UC3) throw Error("predict_window: frames must be 8-bit RGB");
    if (frames[i].size() != frames[0].size()) throw Error("predict_window: frames must all have the same size");
    resized.push_back(view.apply(frames[i]));
    const cv::Mat& rgb = resized.back().isContinuous() ? resized.back() : resized.back().clone();
    const torch::Tensor hwc = torch::from_blob(const_cast<uint8_t*>(rgb.ptr<uint8_t>()), {h, w, 3}, torch::kUInt8);
    images[0][i].copy_(hwc.permute({2, 0, 1}).to(torch::kFloat).div(255.0f));
  }

  net::NetOutputs out;
  try {
    out = on_cpu(impl_->net->forward(images.to(net::torch_device(options.device)), m, options.kv_cache));
  } catch (const c10::Error& e) {
    throw file_error(impl_->info.path, "inference failed: " + net::torch_message(e));
  }
  const torch::Tensor conf = torch::sigmoid(out.conf);
  const bool semantics = out.segmentation.defined() && out.segmentation.size(-1) == kNumClasses;
  if (out.segmentation.defined() && !semantics)
    spdlog::warn("segmentation head has {} classes, not {}: semantics not kept", out.segmentation.size(-1), kNumClasses);
  const torch::Tensor probs = semantics ? torch::softmax(out.segmentation, -1) : torch::Tensor();
  const torch::Tensor motion = out.motion.defined() ? torch::sigmoid(out.motion.select(-1, 0)) : torch::Tensor();

  std::vector<PredictedFrame> result(n + m);
  for (int i = 0; i < n + m; ++i) {
    PredictedFrame& f = result[i];
    f.is_future = i >= n;
    f.local_points = to_vector(out.local_points[0][i]);
    f.world_points = to_vector(out.points[0][i]);
    f.confidence = to_vector(conf[0][i]);
    if (view.kind == NetworkView::Kind::Pad)  // black bars are no scene: nothing there is fused
      for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
          if (view.is_padding(x, y)) f.confidence[static_cast<size_t>(y) * w + x] = 0;
    if (semantics) f.semantics = to_vector(probs[0][i]);
    if (motion.defined()) f.motion = to_vector(motion[0][i]);
    const torch::Tensor pose = out.camera_poses[0][i].contiguous();
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) f.cam_to_world(r, c) = pose[r][c].item<float>();
    f.intrinsics = fit_intrinsics(f.local_points, size.width, size.height);
    {  // future frames carry the last observed image: the nearest colour source (the npz needs one per frame)
      const cv::Mat& rgb = resized[std::min(i, n - 1)];
      f.image.resize(static_cast<size_t>(hw) * 3);
      for (int y = 0; y < size.height; ++y) std::memcpy(&f.image[static_cast<size_t>(y) * w * 3], rgb.ptr<uint8_t>(y), w * 3);
    }
  }
  return result;
}

std::map<std::string, NpyArray> Predictor::run_arrays(const NpyArray& images, int future, bool kv_cache,
                                                      bool intermediates, Device device, bool bf16_trunk) {
  if (images.shape.size() != 5 || images.shape[2] != 3) throw Error("run_arrays: images must be [B, N, 3, H, W]");
  if (bf16_trunk && intermediates) throw Error("run_arrays: a bfloat16 trunk records no intermediates");
  impl_->configure(device, bf16_trunk);
  if (device == Device::Cuda) {  // TF32 matmuls and convolutions would be 1e-3 off the reference
    at::globalContext().setAllowTF32CuBLAS(false);
    at::globalContext().setAllowTF32CuDNN(false);
  }
  const auto values = images.values<float>();
  const torch::Tensor input = torch::from_blob(const_cast<float*>(values.data()), images.shape, torch::kFloat);
  torch::InferenceMode inference;
  net::Trace trace;
  const net::NetOutputs out = on_cpu(
      impl_->net->forward(input.to(net::torch_device(device)), future, kv_cache, intermediates ? &trace : nullptr));
  std::map<std::string, NpyArray> result;
  for (auto& [name, t] : trace) result[name] = to_npy(t);
  result["local_points"] = to_npy(out.local_points);
  result["conf"] = to_npy(out.conf);
  result["camera_poses"] = to_npy(out.camera_poses);
  result["points"] = to_npy(out.points);
  if (out.segmentation.defined()) result["segmentation"] = to_npy(out.segmentation);
  if (out.motion.defined()) result["motion"] = to_npy(out.motion);
  return result;
}

}  // namespace lfg
