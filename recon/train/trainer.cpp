#include "recon/train/trainer.h"

#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/model/net.h"
#include "recon/model/random_weights.h"
#include "recon/model/runtime_info.h"
#include "recon/train/batch.h"
#include "recon/train/distributed.h"
#include "recon/train/loss_log.h"
#include "recon/train/losses.h"
#include "recon/train/progress.h"
#include "recon/train/schedule.h"

namespace lfg::train {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

ActiveLosses active_for(const std::string& stage) {
  ActiveLosses a;  // geometry and pose are on in every stage
  a.segmentation = stage == "segmentation" || stage == "motion" || stage == "all";
  a.motion = stage == "motion" || stage == "all";
  return a;
}

LossWeights weights_of(const LossConfig& l) {
  LossWeights w;
  w.points = l.points;
  w.confidence = l.confidence;
  w.pose = l.pose;
  w.translation = l.translation;
  w.segmentation = l.segmentation;
  w.motion = l.motion;
  w.motion_pos_weight = l.motion_pos_weight;
  w.future = l.future;
  w.huber_delta = l.huber_delta;
  w.conf_threshold = l.conf_threshold;
  w.class_weights = l.class_weights;
  w.photometric = l.photometric;
  w.photometric_future = l.photometric_future;
  w.ssim = l.ssim;
  w.smoothness = l.smoothness;
  w.geometry = l.geometry_consistency;
  w.rays = l.rays;
  w.warp = l.residual_warp ? Warp::kResidual : Warp::kProjected;
  w.road_geometry = l.road_geometry;
  w.road_weighting = l.road_geometry_per_row ? RoadWeighting::kPerRow : RoadWeighting::kPerPixel;
  return w;
}

StudentOutputs student_of(const net::NetOutputs& out) {
  StudentOutputs s;
  s.local_points = out.local_points;
  s.conf = out.conf.squeeze(-1);
  s.poses = out.camera_poses;
  s.segmentation = out.segmentation;
  if (out.motion.defined()) s.motion = out.motion.squeeze(-1);
  return s;
}

// Copies every parameter and buffer of `from` into the same-named tensor of `to`. An init with another
// image encoder than the student's (a pi3-style model starting a street student) gives what the two
// share, the tensors of equal name and shape (decoder, AR transformer, camera head, head decoders);
// the rest keep their fresh values, and the log says how many of each.
void copy_weights(net::Pi3Net& from, net::Pi3Net& to, const std::string& source) {
  torch::NoGradGuard no_grad;
  const bool shared_only = from->config().street_encoder() != to->config().street_encoder();
  int copied = 0, fresh = 0;
  auto copy = [&](const torch::OrderedDict<std::string, torch::Tensor>& src,
                  torch::OrderedDict<std::string, torch::Tensor> dst) {
    for (auto& item : dst) {
      const torch::Tensor* s = src.find(item.key());
      const bool fits = s && s->sizes() == item.value().sizes();
      // A student may add the frame-order table to an init without one: it starts at zero, so the
      // student starts as exactly the init's function.
      if (!s && item.key() == "frame_order_embed") continue;
      if (!fits && shared_only) {
        ++fresh;
        continue;
      }
      if (!s) throw file_error(source, "has no tensor '" + item.key() + "' that the student needs");
      if (!fits) throw file_error(source, "tensor '" + item.key() + "' has another shape than the configured student");
      item.value().copy_(*s);
      ++copied;
    }
  };
  copy(from->named_parameters(), to->named_parameters());
  copy(from->named_buffers(), to->named_buffers());
  if (shared_only)
    spdlog::info("{}: {} tensors shared with the student; its other {} are its own (the encoder's from encoder_init when given)",
                 source, copied, fresh);
}

// "synthetic", or the mix: "synthetic 50 %, CamVid 30 %, video 20 %".
std::string data_summary(const DataConfig& d) {
  const double total = d.mix_base + d.mix_camvid + d.mix_video;
  if (d.mix_camvid <= 0 && d.mix_video <= 0) return d.source;
  std::string out;
  auto part = [&](const std::string& name, double w) {
    if (w <= 0) return;
    if (!out.empty()) out += ", ";
    out += name + " " + std::to_string(static_cast<int>(100 * w / total + 0.5)) + " %";
  };
  part(d.source, d.mix_base);
  part("CamVid", d.mix_camvid);
  part("video", d.mix_video);
  return out;
}

std::string step_name(const char* prefix, int step, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s-%06d%s", prefix, step, ext);
  return buf;
}

// torch::save writes its archive straight to a named file and throws from a destructor when the disk
// is full (std::terminate and a backtrace); into memory it cannot fail, and the bytes then go to the
// disk the way every other output does.
void save_optimizer_atomic(const torch::optim::Optimizer& optimizer, const fs::path& path) {
  std::ostringstream bytes;
  torch::save(optimizer, bytes);
  write_file_atomic(path, bytes.str());
}

}  // namespace

struct Trainer::Impl {
  TrainConfig c;
  TrainOptions o;
  fs::path dir;
  net::Pi3Net net{nullptr};
  std::unique_ptr<torch::optim::AdamW> opt;
  std::vector<double> lr_scales;  // per parameter group, times the schedule's rate
  int step = 0;
  LossLog log{LossTerms::names()};
  int last_checkpoint = -1;
  // Device and distributed hooks (recon/train/distributed.h); group is null for one process.
  torch::Device device{torch::kCPU};
  std::unique_ptr<ProcessGroup> group;
  int rank() const { return o.distributed.rank; }
  int world() const { return o.distributed.world_size; }

  Impl(TrainConfig config, TrainOptions options) : c(std::move(config)), o(std::move(options)) {
    configure_torch_cpu(c.threads);
    check_batch_split(c.batch, o.distributed);
    device = net::torch_device(o.device, o.distributed.active() ? o.distributed.local_rank : -1);
    group = join_process_group(o.distributed, device);
    dir = o.checkpoint_dir.empty() ? fs::path(o.out.string() + ".train") : o.checkpoint_dir;
    ensure_writable_dir(dir);
    net = net::Pi3Net(c.model);
    // The random start goes through the weights file (one generator for every rank), named as the
    // temporary it is: a run killed while it exists leaves no file that looks like an output, and the
    // next run, resumed or not, removes it.
    const fs::path tmp = dir / ("random-init-" + std::to_string(rank()) + ".safetensors.tmp");
    std::error_code no_leftover;
    fs::remove(tmp, no_leftover);
    if (!c.init.empty()) {
      net::Pi3Net start = net::load_net(c.init);
      copy_weights(start, net, c.init.string());
    } else {
      write_random_weights(tmp, c.model, c.init_seed);
      net::Pi3Net start = net::load_net(tmp);
      copy_weights(start, net, tmp.string());
      fs::remove(tmp);
    }
    if (!c.encoder_init.empty()) net::transplant_street_encoder(net, c.encoder_init);
    if (c.model.street_encoder() && c.freeze_encoder)
      for (auto& p : net->street_encoder->parameters()) p.requires_grad_(false);
    net->to(device);
    // AdamW; no weight decay on gains, biases, tokens and embeddings (1-D, or the few non-matrix
    // tables), the usual transformer practice. A frozen encoder is not the optimiser's.
    // A fine-tuned street encoder is a group of its own: at encoder_lr_scale of the rate, and without
    // weight decay, which would pull its pretrained weights towards zero.
    std::vector<torch::Tensor> decay, no_decay, encoder;
    for (auto& p : net->named_parameters()) {
      if (!p.value().requires_grad()) continue;
      if (c.model.street_encoder() && p.key().rfind("encoder.", 0) == 0) {
        encoder.push_back(p.value());
        continue;
      }
      const bool matrix = p.value().dim() >= 2 && p.key().find("embed") == std::string::npos &&
                          p.key().find("token") == std::string::npos;
      (matrix ? decay : no_decay).push_back(p.value());
    }
    auto adam = torch::optim::AdamWOptions(c.optim.lr)
                    .betas({c.optim.beta1, c.optim.beta2})
                    .eps(c.optim.eps)
                    .weight_decay(c.optim.weight_decay);
    std::vector<torch::optim::OptimizerParamGroup> groups;
    groups.emplace_back(decay, std::make_unique<torch::optim::AdamWOptions>(adam));
    auto adam_no_decay = adam;
    adam_no_decay.weight_decay(0.0);
    groups.emplace_back(no_decay, std::make_unique<torch::optim::AdamWOptions>(adam_no_decay));
    lr_scales = {1.0, 1.0};
    if (!encoder.empty()) {
      groups.emplace_back(encoder, std::make_unique<torch::optim::AdamWOptions>(adam_no_decay));
      lr_scales.push_back(c.encoder_lr_scale);
    }
    opt = std::make_unique<torch::optim::AdamW>(std::move(groups), adam);
    if (o.resume) resume();
    if (group) group->broadcast_from_main(*net);
  }

  void resume() {
    const fs::path state_path = dir / "state.json";
    if (!fs::exists(state_path)) throw file_error(state_path.string(), "no checkpoint to resume from");
    std::ifstream in(state_path);
    const json state = json::parse(in, nullptr, false);
    if (state.is_discarded() || !state.contains("step") || !state.contains("config"))
      throw file_error(state_path.string(), "is not a training state");
    if (json::parse(c.to_json()) != state["config"])
      throw file_error(state_path.string(), "was written with another config; resume with the same one");
    step = state["step"].get<int>();
    const fs::path weights = dir / state["weights"].get<std::string>();
    net::Pi3Net saved = net::load_net(weights);
    copy_weights(saved, net, weights.string());
    const fs::path optimizer = dir / state["optimizer"].get<std::string>();
    try {
      torch::load(*opt, optimizer.string(), device);
    } catch (const c10::Error& e) {
      throw file_error(optimizer.string(), "cannot read the optimiser state");
    }
    if (fs::exists(dir / "losses.csv")) log.load_csv(dir / "losses.csv", step + 1);
    last_checkpoint = step;
    spdlog::info("resuming {} at step {}", dir.string(), step);
  }

  LossTerms forward(const std::vector<TrainSample>& samples, const std::string& stage) {
    const Batch b = to_device(make_batch(samples), device);
    net::NetOutputs out;
    {
      const net::CudaAutocast autocast(device);  // bf16 on CUDA; the losses run in float32
      out = net::in_float32(net->forward(b.images, c.future));
    }
    return lfg_loss(student_of(out), b.targets, weights_of(c.losses), active_for(stage), b.observed);
  }

  std::vector<torch::Tensor> trainable() const {
    std::vector<torch::Tensor> out;
    for (const auto& p : net->parameters())
      if (p.requires_grad()) out.push_back(p);
    return out;
  }

  static StepLosses values_of(const LossTerms& t) { return {t.total.item<double>(), t.values()}; }

  StepLosses train_step(const std::vector<TrainSample>& samples) {
    const auto start = std::chrono::steady_clock::now();
    const std::string stage = c.stage_at(step).name;
    const double lr = learning_rate(c.optim, step, c.total_steps());
    for (size_t g = 0; g < opt->param_groups().size(); ++g)
      static_cast<torch::optim::AdamWOptions&>(opt->param_groups()[g].options()).lr(lr * lr_scales[g]);
    const uint64_t dropout_seed = stream_seed(c.seed ^ 0xD20Full, static_cast<uint64_t>(step));
    torch::manual_seed(rank() == 0 ? dropout_seed : stream_seed(dropout_seed, rank()));  // other masks per rank
    net->train();
    const LossTerms terms = forward(samples, stage);
    opt->zero_grad();
    terms.total.backward();
    if (group) group->average_gradients(trainable());
    const double grad_norm = torch::nn::utils::clip_grad_norm_(trainable(), c.optim.grad_clip);
    // Every rank sees the same means and norm, so all stop together (none waits on a collective).
    StepLosses v = values_of(terms);
    if (group) v = group->mean(v);
    refuse_non_finite(v, grad_norm, samples);  // before the step: the weights stay those of the last good one
    opt->step();
    ++step;
    log.add({step, "train", stage, lr, v.total, v.terms,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    return v;
  }

  // Where the last good weights are, for a message about stopping.
  std::string kept_checkpoint() const {
    return last_checkpoint >= 0 ? "the checkpoint of step " + std::to_string(last_checkpoint) + " in " + dir.string() + " is kept"
                                : "no checkpoint was written yet";
  }

  // One NaN or infinite loss or gradient would make every weight NaN at this step's update.
  void refuse_non_finite(const StepLosses& v, double grad_norm, const std::vector<TrainSample>& samples) const {
    std::string what;
    for (size_t i = 0; i < v.terms.size() && what.empty(); ++i)
      if (!std::isfinite(v.terms[i])) what = "the loss term '" + LossTerms::names()[i] + "' is " + std::to_string(v.terms[i]);
    if (what.empty() && !std::isfinite(v.total)) what = "the total loss is " + std::to_string(v.total);
    if (what.empty() && !std::isfinite(grad_norm)) what = "the gradient norm is " + std::to_string(grad_norm);
    if (what.empty()) return;
    std::string sources;
    for (const TrainSample& s : samples) sources += (sources.empty() ? "" : ", ") + s.description;
    throw Error("training step " + std::to_string(step + 1) + ": " + what + " on the batch of " + printable_excerpt(sources, 200) +
                (world() > 1 ? " (rank " + std::to_string(rank()) + ")" : "") + "; stopped, " + kept_checkpoint());
  }

  StepLosses evaluate(const std::vector<TrainSample>& samples, const std::string& stage) {
    torch::NoGradGuard no_grad;
    net->eval();
    StepLosses sum;
    sum.terms.assign(LossTerms::names().size(), 0.0);
    for (const TrainSample& s : samples) {
      const StepLosses v = values_of(forward({s}, stage));
      sum.total += v.total / samples.size();
      for (size_t i = 0; i < v.terms.size(); ++i) sum.terms[i] += v.terms[i] / samples.size();
    }
    return sum;
  }

  void save_checkpoint() {
    if (rank() != 0) {  // rank 0 writes for all
      last_checkpoint = step;
      return;
    }
    const std::string weights = step_name("weights", step, ".safetensors"),
                      optimizer = step_name("optimizer", step, ".pt");
    net::save_net(net, dir / weights);  // every file here is written aside and renamed into place
    save_optimizer_atomic(*opt, dir / optimizer);
    log.save_csv(dir / "losses.csv");
    log.save_plot(dir / "losses.png");
    const json state = {{"step", step}, {"weights", weights}, {"optimizer", optimizer},
                        {"config", json::parse(c.to_json())}};
    write_file_atomic(dir / "state.json", state.dump(1));
    for (const auto& e : fs::directory_iterator(dir)) {  // older checkpoints are superseded
      const std::string name = e.path().filename().string();
      if ((name.rfind("weights-", 0) == 0 || name.rfind("optimizer-", 0) == 0) && name != weights && name != optimizer)
        fs::remove(e.path());
    }
    net::save_net(net, o.out);
    last_checkpoint = step;
  }

  void run() {
    const std::unique_ptr<SampleSource> source = make_sample_source(c);
    std::vector<TrainSample> validation;
    if (rank() == 0)  // rank 0 validates for all
      for (int i = 0; i < source->validation_count(); ++i) validation.push_back(source->validation_sample(i));
    const int total = c.total_steps();
    const int end = o.stop_after > 0 ? std::min(total, step + o.stop_after) : total;
    spdlog::info("training {} steps ({} to go) on {}; checkpoints in {}", total, end - step, data_summary(c.data),
                 dir.string());
    auto fetch = [&source, this](int s) {
      std::vector<TrainSample> batch;
      for (int b = rank(); b < c.batch; b += world()) batch.push_back(source->train_sample(s, b));
      return batch;
    };
    ProgressBar bar(total, step, o.progress);
    // The next batch is made (rendered, augmented) while the current step trains.
    std::future<std::vector<TrainSample>> next;
    if (step < end) next = std::async(std::launch::async, fetch, step);
    while (step < end) {
      std::vector<TrainSample> batch;
      try {
        batch = next.get();
      } catch (const Error& e) {  // a teacher file refused (NaN, say): the step it was for is named too
        throw Error(std::string(e.what()) + "; training stopped at step " + std::to_string(step + 1) + ", " +
                    kept_checkpoint());
      }
      if (step + 1 < end) next = std::async(std::launch::async, fetch, step + 1);
      const StepLosses v = train_step(batch);
      char status[96];
      std::snprintf(status, sizeof status, "loss %.4f  lr %.1e  %s", v.total, log.rows().back().lr,
                    c.stage_at(step - 1).name.c_str());
      bar.update(step, status);
      if (!validation.empty() && (step % c.validation_every == 0 || step == total)) validate(validation);
      if (step % c.checkpoint_every == 0 || step == end) save_checkpoint();
    }
    bar.finish();
    if (last_checkpoint != step) save_checkpoint();
    spdlog::info("wrote {} (step {} of {})", o.out.string(), step, total);
  }

  void validate(const std::vector<TrainSample>& validation) {
    const auto start = std::chrono::steady_clock::now();
    const std::string stage = c.stage_at(step - 1).name;
    const StepLosses v = evaluate(validation, stage);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    log.add({step, "validation", stage, learning_rate(c.optim, step - 1, c.total_steps()), v.total, v.terms, seconds});
    std::ostringstream terms;
    for (size_t i = 0; i < v.terms.size(); ++i) terms << ' ' << LossTerms::names()[i] << ' ' << v.terms[i];
    spdlog::info("step {} validation loss {:.4f}:{}", step, v.total, terms.str());
  }
};

Trainer::Trainer(TrainConfig config, TrainOptions options)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(options))) {}
Trainer::~Trainer() = default;
int Trainer::step() const { return impl_->step; }
StepLosses Trainer::train_step(const std::vector<TrainSample>& batch) { return impl_->train_step(batch); }
StepLosses Trainer::evaluate(const std::vector<TrainSample>& samples) {
  return impl_->evaluate(samples, impl_->c.stage_at(impl_->step).name);
}
void Trainer::save_checkpoint() { impl_->save_checkpoint(); }
void Trainer::write_weights(const fs::path& path) { net::save_net(impl_->net, path); }
void Trainer::run() { impl_->run(); }
const std::vector<std::string>& Trainer::term_names() { return LossTerms::names(); }

}  // namespace lfg::train
