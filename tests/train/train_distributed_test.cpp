// Distributed training on c10d (Gloo on the CPU): the launcher's environment as the trainer reads
// it, and two ranks on 127.0.0.1 that train a tiny student to the same weights on both ranks and to
// the weights of one process given the whole batch, then resume in one process.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "recon/error.h"
#include "recon/model/safetensors.h"
#include "recon/train/distributed_env.h"
#include "recon/train/loss_log.h"
#include "recon/train/trainer.h"
#include "tests/common/test_support.h"

namespace lfg::train {
namespace {
namespace fs = std::filesystem;

DistributedEnv env_of(const std::map<std::string, std::string>& vars) {
  return distributed_env([&](const char* name) -> const char* {
    const auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  });
}

TEST(TrainDistributedEnv, NoLauncherIsOneProcess) {
  const DistributedEnv e = env_of({});
  EXPECT_FALSE(e.active());
  EXPECT_EQ(e.rank, 0);
  EXPECT_EQ(e.world_size, 1);
}

TEST(TrainDistributedEnv, ReadsTorchrunsVariables) {
  const DistributedEnv e = env_of({{"RANK", "3"}, {"WORLD_SIZE", "4"}, {"LOCAL_RANK", "1"},
                                   {"MASTER_ADDR", "10.0.0.5"}, {"MASTER_PORT", "29600"}, {"SLURM_PROCID", "0"},
                                   {"SLURM_NTASKS", "8"}});  // torchrun's win over Slurm's
  EXPECT_TRUE(e.active());
  EXPECT_FALSE(e.is_main());
  EXPECT_EQ(e.rank, 3);
  EXPECT_EQ(e.world_size, 4);
  EXPECT_EQ(e.local_rank, 1);
  EXPECT_EQ(e.master_addr, "10.0.0.5");
  EXPECT_EQ(e.master_port, 29600);
}

TEST(TrainDistributedEnv, ReadsSlurmsVariables) {
  const DistributedEnv e =
      env_of({{"SLURM_PROCID", "5"}, {"SLURM_NTASKS", "8"}, {"SLURM_LOCALID", "1"}, {"MASTER_ADDR", "node7"}});
  EXPECT_EQ(e.rank, 5);
  EXPECT_EQ(e.world_size, 8);
  EXPECT_EQ(e.local_rank, 1);
  EXPECT_EQ(e.master_addr, "node7");
  EXPECT_EQ(e.master_port, 29500);  // torchrun's default
}

TEST(TrainDistributedEnv, RejectsWhatALauncherNeverSets) {
  auto message = [](const std::map<std::string, std::string>& vars) {
    try {
      env_of(vars);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"RANK", "2"}, {"WORLD_SIZE", "2"}, {"MASTER_ADDR", "h"}}),
            "environment RANK='2': not a whole number in 0..1");
  EXPECT_EQ(message({{"RANK", "0"}, {"WORLD_SIZE", "two"}, {"MASTER_ADDR", "h"}}),
            "environment WORLD_SIZE='two': not a whole number in 1..1048576");
  EXPECT_EQ(message({{"WORLD_SIZE", "2"}, {"MASTER_ADDR", "h"}}), "environment WORLD_SIZE=2 but RANK is not set");
  EXPECT_EQ(message({{"RANK", "1"}, {"WORLD_SIZE", "2"}}),
            "environment WORLD_SIZE=2 but MASTER_ADDR (the host of rank 0) is not set");
  EXPECT_EQ(message({{"RANK", "0"}, {"WORLD_SIZE", "2"}, {"MASTER_ADDR", "h"}, {"MASTER_PORT", "70000"}}),
            "environment MASTER_PORT='70000': not a whole number in 1..65535");
  DistributedEnv three;
  three.world_size = 3;
  EXPECT_THROW(check_batch_split(4, three), Error);
  EXPECT_NO_THROW(check_batch_split(6, three));
}

// A port nobody listens on now (the kernel's pick for a socket bound to port 0).
int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  ::close(s);
  return ok ? ntohs(a.sin_port) : 29517;
}

struct WeightDifference {
  double max = 0;
  int64_t above_1e6 = 0, weights = 0;  // weights that differ by more than 1e-6, of all
  double fraction_above() const { return weights ? static_cast<double>(above_1e6) / weights : 1; }
};

WeightDifference weight_difference(const fs::path& a, const fs::path& b) {
  const SafetensorsFile fa = SafetensorsFile::open(a), fb = SafetensorsFile::open(b);
  EXPECT_EQ(fa.tensors().size(), fb.tensors().size());
  WeightDifference d;
  for (const TensorEntry& e : fa.tensors()) {
    const TensorEntry* other = fb.find(e.name);
    if (!other) {
      ADD_FAILURE() << b << " has no " << e.name;
      return {1e30, 1, 1};
    }
    const std::vector<float> va = fa.read_float(e), vb = fb.read_float(*other);
    if (va.size() != vb.size()) return {1e30, 1, 1};
    for (size_t i = 0; i < va.size(); ++i) {
      const double diff = std::abs(static_cast<double>(va[i]) - vb[i]);
      d.max = std::max(d.max, diff);
      d.above_1e6 += diff > 1e-6;
    }
    d.weights += static_cast<int64_t>(va.size());
  }
  return d;
}

std::vector<double> train_losses(const fs::path& csv) {
  LossLog log(Trainer::term_names());
  log.load_csv(csv, 1 << 30);
  std::vector<double> totals;
  for (const LossRow& r : log.rows())
    if (r.split == "train") totals.push_back(r.total);
  return totals;
}

// A pi3-style student (no AR transformer, so no dropout: the masks of one process cannot equal
// those of two) on 56x42 frames, 2 observed, global batch 2, augmentation on.
constexpr const char* kConfig = R"({
  "model": {"enc_embed_dim": 32, "enc_depth": 1, "enc_num_heads": 2, "enc_img_size": 56,
            "dec_embed_dim": 32, "dec_depth": 2, "dec_num_heads": 2,
            "head_dec_embed_dim": 32, "head_dec_depth": 1, "head_dec_num_heads": 2,
            "point_dec_out_dim": 32, "camera_dec_out_dim": 16, "segmentation_num_classes": 7, "motion_channels": 1},
  "input_width": 56, "input_height": 42, "observed": 2, "future": 0, "batch": 2, "threads": 1,
  "stages": [{"name": "all", "steps": 4}], "optimizer": {"lr": 0.002, "warmup_steps": 0},
  "data": {"validation_clips": 1, "max_start_frame": 5}, "checkpoint_every": 100, "validation_every": 100})";

// Float32 rounding is all that may differ: one process sums the two clips' gradients inside one
// backward pass, two ranks add theirs in the all-reduce. AdamW divides each weight's step by its own
// gradient's size, so where the two clips' gradients cancel, rounding-level gradients still take
// steps of up to lr: measured after 2 steps, 90 of 216,882 weights differ by more than 1e-6, the
// largest by 8.8e-5 (0.044 lr), and the same at step 4 after a resume. Tolerance: at most 0.1 % of
// the weights beyond 1e-6, none beyond 0.1 lr. Between the ranks: bit for bit.
constexpr double kLearningRate = 0.002;
void expect_same_training(const WeightDifference& d, const std::string& what) {
  std::printf("%s: max|dw| %.3g, %lld of %lld weights beyond 1e-6\n", what.c_str(), d.max,
              static_cast<long long>(d.above_1e6), static_cast<long long>(d.weights));
  EXPECT_LE(d.fraction_above(), 1e-3) << what;
  EXPECT_LE(d.max, 0.1 * kLearningRate) << what;
}

// The local address of the socket listening on `port` as /proc/net/tcp and tcp6 write it (hex, as
// the kernel stores it), or "" when none listens.
std::string listening_address(int port) {
  char port_hex[8];
  std::snprintf(port_hex, sizeof port_hex, ":%04X", port);
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state;
      fields >> slot >> local >> remote >> state;
      if (state == "0A" && local.size() > 5 && local.compare(local.size() - 5, 5, port_hex) == 0)
        return local.substr(0, local.size() - 5);
    }
  }
  return "";
}

// Issue 32: rank 0's TCPStore listened on every interface ([::], 0.0.0.0) with MASTER_ADDR=127.0.0.1.
// Rank 0 alone waits for rank 1 with its store up: it must listen on 127.0.0.1 only.
TEST(TrainDistributed, RankZerosStoreListensOnMasterAddrOnly) {
  const fs::path dir = test::scratch_dir("distributed-listen");
  std::ofstream(dir / "config.json") << kConfig;
  const int port = free_port();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int log = ::open((dir / "rank-0.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(log, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    const std::string command = "exec env WORLD_SIZE=2 RANK=0 MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(port) +
                                " LFG_DIST_TIMEOUT_S=30 " + LFG_TRAIN_WORKER + " " + (dir / "config.json").string() +
                                " " + dir.string() + " 1";
    execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string address;
  for (int i = 0; i < 300 && address.empty(); ++i) {  // up to 30 s for LibTorch to load and listen
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    address = listening_address(port);
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  // 127.0.0.1 in /proc/net/tcp, or ::ffff:127.0.0.1 in tcp6 (each 32-bit word in host order).
  EXPECT_TRUE(address == "0100007F" || address == "0000000000000000FFFF00000100007F")
      << "listening on '" << address << "' (empty: not at all; all zeros: every interface)";
}

TEST(TrainDistributed, TwoRanksTakeTheStepsOfOneProcessAndResumeInOne) {
  const fs::path dir = test::scratch_dir("distributed");
  const fs::path config = dir / "config.json";
  std::ofstream(config) << kConfig;

  // One process, the whole batch: 2 steps, then resumed to 4.
  TrainOptions single;
  single.out = dir / "single" / "w.safetensors";
  single.progress = false;
  single.stop_after = 2;
  fs::create_directories(single.out.parent_path());
  Trainer(load_train_config(config), single).run();
  fs::copy_file(single.out, dir / "single-2.safetensors");
  single.resume = true;
  single.stop_after = 0;
  Trainer(load_train_config(config), single).run();

  // Two ranks on 127.0.0.1, one clip each, for the first 2 steps.
  const fs::path two = dir / "two";
  fs::create_directories(two);
  const std::string worker = std::string(LFG_TRAIN_WORKER) + " " + config.string() + " " + two.string() + " 2";
  const std::string command = "export WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(free_port()) +
                              " LFG_DIST_TIMEOUT_S=60; "
                              "RANK=0 LOCAL_RANK=0 " + worker + " > " + (two / "rank-0.log").string() + " 2>&1 & p0=$!; "
                              "RANK=1 LOCAL_RANK=1 " + worker + " > " + (two / "rank-1.log").string() + " 2>&1 & p1=$!; "
                              "wait $p0; r0=$?; wait $p1; r1=$?; cat " + (two / "rank-0.log").string() + " " +
                              (two / "rank-1.log").string() + "; exit $((r0 | r1))";
  std::string output;
  ASSERT_EQ(test::run_command(command, &output), 0) << output;

  EXPECT_EQ(weight_difference(two / "rank-0.safetensors", two / "rank-1.safetensors").max, 0.0);
  expect_same_training(weight_difference(two / "rank-0.safetensors", dir / "single-2.safetensors"),
                       "two ranks vs one process, step 2");
  const WeightDifference moved = weight_difference(dir / "single-2.safetensors", single.out);
  EXPECT_GT(moved.fraction_above(), 0.9);  // steps 3-4 move almost every weight, so agreement means something
  // Rank 0 alone wrote the checkpoint and the output; its curve is the global batch's.
  EXPECT_TRUE(fs::exists(two / "train" / "state.json"));
  EXPECT_EQ(weight_difference(two / "w.safetensors", two / "rank-0.safetensors").max, 0.0);
  const std::vector<double> curve_two = train_losses(two / "train" / "losses.csv"),
                            curve_one = train_losses(single.out.string() + ".train/losses.csv");
  ASSERT_EQ(curve_two.size(), 2u);
  ASSERT_EQ(curve_one.size(), 4u);
  for (int s = 0; s < 2; ++s) EXPECT_NEAR(curve_two[s], curve_one[s], 1e-5 * curve_one[s]) << "step " << s + 1;

  // The two-rank checkpoint resumed by one process ends where the single process did.
  TrainOptions resumed;
  resumed.out = two / "w.safetensors";
  resumed.checkpoint_dir = two / "train";
  resumed.resume = true;
  resumed.progress = false;
  Trainer(load_train_config(config), resumed).run();
  expect_same_training(weight_difference(resumed.out, single.out), "two ranks then one vs one throughout, step 4");
}

}  // namespace
}  // namespace lfg::train
