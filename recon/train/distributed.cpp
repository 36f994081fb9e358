#include "recon/train/distributed.h"

#include <spdlog/spdlog.h>
#include <torch/torch.h>
#include <torch/version.h>

#include <cstdlib>
#include <optional>

// The c10d headers of LibTorch 1.13 and 2.x; USE_C10D_GLOO (and USE_C10D_NCCL) come from CMake,
// which sets them where the Gloo (NCCL) headers were found.
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#ifdef USE_C10D_NCCL
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

#include "recon/error.h"
#include "recon/model/net.h"
#include "recon/train/listen_address.h"

namespace lfg::train {
namespace {

// LibTorch 2.0 split the collectives out of c10d::ProcessGroup into c10d::Backend, which Gloo and
// NCCL implement; 1.13's backends are ProcessGroups themselves.
#if TORCH_VERSION_MAJOR >= 2
using Backend = c10d::Backend;
#else
using Backend = c10d::ProcessGroup;
#endif

// All-reduce buckets: large enough to amortise a collective's latency, small enough that the flat
// copy costs little next to the gradients themselves.
constexpr int64_t kBucketElements = int64_t(16) << 20;  // 64 MB of float32

#ifdef USE_C10D_GLOO
bool is_loopback(const std::string& host) { return host == "localhost" || host.rfind("127.", 0) == 0; }

// Where Gloo listens: GLOO_SOCKET_IFNAME as PyTorch honours it, the loopback interface for a run on
// one machine at 127.0.0.1, else the address this host's name resolves to.
std::shared_ptr<::gloo::transport::Device> gloo_device(const DistributedEnv& env) {
  if (const char* iface = std::getenv("GLOO_SOCKET_IFNAME")) return c10d::ProcessGroupGloo::createDeviceForInterface(iface);
  if (is_loopback(env.master_addr)) return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  return c10d::ProcessGroupGloo::createDefaultDevice();
}
#endif

}  // namespace

struct ProcessGroup::Impl {
  DistributedEnv env;
  torch::Device device{torch::kCPU};
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<Backend> backend;

  void wait(c10::intrusive_ptr<c10d::Work> work) const {
    try {
      work->wait();
    } catch (const c10::Error& e) {
      throw Error("distributed training, rank " + std::to_string(env.rank) + ": a collective failed (another rank "
                  "stopped?): " + net::torch_message(e));
    }
  }

  void allreduce_sum(torch::Tensor& flat) const {
    std::vector<torch::Tensor> tensors{flat};
    wait(backend->allreduce(tensors));
  }
};

ProcessGroup::ProcessGroup(const DistributedEnv& env, const torch::Device& device) : impl_(std::make_unique<Impl>()) {
  impl_->env = env;
  impl_->device = device;
  const std::string where = env.master_addr + ":" + std::to_string(env.master_port);
  const auto timeout = std::chrono::milliseconds(int64_t(env.timeout_seconds) * 1000);
  try {
    c10d::TCPStoreOptions options;
    options.port = static_cast<std::uint16_t>(env.master_port);
    options.isServer = env.is_main();
    options.numWorkers = static_cast<std::size_t>(env.world_size);
    options.waitWorkers = true;
    options.timeout = timeout;
    {
      std::optional<ScopedListenAddress> listen;  // rank 0's store: on MASTER_ADDR only, not every interface
      if (env.is_main()) listen.emplace(env.master_addr, env.master_port);
      impl_->store = c10::make_intrusive<c10d::TCPStore>(env.master_addr, options);
    }
    if (device.is_cuda()) {
#ifdef USE_C10D_NCCL
      auto nccl = c10d::ProcessGroupNCCL::Options::create();
      nccl->timeout = timeout;
      impl_->backend = c10::make_intrusive<c10d::ProcessGroupNCCL>(impl_->store, env.rank, env.world_size, nccl);
#else
      throw Error("distributed training on CUDA needs NCCL, and this build found no nccl.h (docs/gpus-and-distributed.md, "
                  "\"Building against another LibTorch\")");
#endif
    } else {
#ifdef USE_C10D_GLOO
      auto gloo = c10d::ProcessGroupGloo::Options::create(timeout);
      gloo->devices.push_back(gloo_device(env));
      impl_->backend = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, env.rank, env.world_size, gloo);
#else
      throw Error("distributed training needs Gloo, and this build found no Gloo headers (Debian: libgloo-dev)");
#endif
    }
  } catch (const Error&) {
    throw;
  } catch (const c10::Error& e) {
    throw Error("distributed training, rank " + std::to_string(env.rank) + " of " + std::to_string(env.world_size) +
                ": cannot join the group at " + where + ": " + net::torch_message(e));
  } catch (const std::exception& e) {  // Gloo's own exceptions on a failed connect
    throw Error("distributed training, rank " + std::to_string(env.rank) + " of " + std::to_string(env.world_size) +
                ": cannot join the group at " + where + ": " + e.what());
  }
  spdlog::info("rank {} of {} joined the {} group at {}", env.rank, env.world_size, device.is_cuda() ? "NCCL" : "Gloo",
               where);
}

ProcessGroup::~ProcessGroup() = default;

void ProcessGroup::average_gradients(const std::vector<torch::Tensor>& parameters) {
  torch::NoGradGuard no_grad;
  const int64_t n = static_cast<int64_t>(parameters.size());
  // Which parameters have a gradient on how many ranks.
  std::vector<float> mine(n);
  for (int64_t i = 0; i < n; ++i) mine[i] = parameters[i].grad().defined() ? 1.0f : 0.0f;
  torch::Tensor counts = torch::tensor(mine).to(impl_->device);
  impl_->allreduce_sum(counts);
  counts = counts.to(torch::kCPU);
  const float* count = counts.data_ptr<float>();
  const double scale = 1.0 / impl_->env.world_size;

  std::vector<int64_t> bucket;  // parameter indices
  int64_t elements = 0;
  auto flush = [&] {
    if (bucket.empty()) return;
    std::vector<torch::Tensor> parts;
    for (int64_t i : bucket) {
      const torch::Tensor& p = parameters[i];
      parts.push_back(p.grad().defined() ? p.grad().reshape(-1) : torch::zeros({p.numel()}, p.options()));
    }
    torch::Tensor flat = torch::cat(parts);
    impl_->allreduce_sum(flat);
    flat.mul_(scale);
    int64_t offset = 0;
    for (int64_t i : bucket) {
      torch::Tensor p = parameters[i];
      const torch::Tensor reduced = flat.narrow(0, offset, p.numel()).view_as(p);
      if (p.grad().defined()) {
        p.mutable_grad().copy_(reduced);
      } else {
        p.mutable_grad() = reduced.clone();
      }
      offset += p.numel();
    }
    bucket.clear();
    elements = 0;
  };
  for (int64_t i = 0; i < n; ++i) {
    if (count[i] == 0) continue;  // no rank has a gradient: the optimiser skips it everywhere
    bucket.push_back(i);
    elements += parameters[i].numel();
    if (elements >= kBucketElements) flush();
  }
  flush();
}

void ProcessGroup::broadcast_from_main(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> tensors = module.parameters();
  for (const torch::Tensor& b : module.buffers()) tensors.push_back(b);
  for (const torch::Tensor& t : tensors) {
    std::vector<torch::Tensor> one{t.detach()};
    c10d::BroadcastOptions options;
    options.rootRank = 0;
    impl_->wait(impl_->backend->broadcast(one, options));
  }
}

StepLosses ProcessGroup::mean(const StepLosses& losses) {
  std::vector<double> values{losses.total};
  values.insert(values.end(), losses.terms.begin(), losses.terms.end());
  torch::Tensor t = torch::tensor(values, torch::TensorOptions().dtype(torch::kDouble)).to(impl_->device);
  impl_->allreduce_sum(t);
  t = (t.to(torch::kCPU) / impl_->env.world_size).contiguous();
  const double* v = t.data_ptr<double>();
  return {v[0], std::vector<double>(v + 1, v + t.numel())};
}

std::unique_ptr<ProcessGroup> join_process_group(const DistributedEnv& env, const torch::Device& device) {
  if (!env.active()) return nullptr;
  return std::make_unique<ProcessGroup>(env, device);
}

}  // namespace lfg::train
