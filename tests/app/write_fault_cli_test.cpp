// Faults while a command writes, end to end (issue 17, item 4): predict (its per-window cache and the
// prediction), fuse (the scene folder and every export) and train (checkpoints, curves, weights), each
//  - on a full disk: a file size limit (prlimit --fsize) with SIGXFSZ ignored, so writes past it fail
//    with EFBIG as on a full disk; the command must exit 1 with one line naming a file, and leave no
//    temporary file;
//  - killed mid-write: the same limit with SIGXFSZ's default action, which ends the process inside
//    write() with no handler or destructor run (as SIGKILL does), at several limits so the kill falls
//    in different files; and a real SIGKILL sent as soon as a temporary file appears;
//  - into a read-only folder: one line, exit 1, nothing written.
// After every fault each file under its final name must equal the same file of a clean run (nothing
// half-written is ever taken for a whole one), and a rerun must give the clean run's outputs and
// leave no temporary file behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "recon/npz.h"
#include "tests/common/test_support.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool is_temporary(const fs::path& p) { return p.filename().string().find(".tmp") != std::string::npos; }

// Timings are the only thing that differs between two clean runs: they are dropped before comparing,
// also inside JSON held as a string (a prediction's options).
void drop_seconds(json& j) {
  if (j.is_string() && !j.get<std::string>().empty() && j.get<std::string>()[0] == '{') {
    json inner = json::parse(j.get<std::string>(), nullptr, false);
    if (!inner.is_discarded()) {
      drop_seconds(inner);
      j = inner.dump();
    }
  } else if (j.is_object()) {
    j.erase("seconds");
    for (auto& [key, value] : j.items()) drop_seconds(value);
  } else if (j.is_array()) {
    for (auto& value : j) drop_seconds(value);
  }
}

json json_without_seconds(const std::string& text) {
  json j = json::parse(text);
  drop_seconds(j);
  return j;
}

// A file's content as compared between runs; throws when the file does not parse (half-written).
std::string comparable(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".json") return json_without_seconds(read_all(p)).dump();
  if (ext == ".npz") {  // arrays byte for byte; the meta JSON without its timings
    std::string out;
    for (const auto& [name, a] : read_npz(p)) {
      std::string bytes(a.data.begin(), a.data.end());
      out += name + ":" + a.dtype + ":" + (name == "meta" ? json_without_seconds(bytes).dump() : bytes) + ";";
    }
    return out;
  }
  if (p.filename() == "losses.csv") {  // its last column is each step's time
    std::istringstream in(read_all(p));
    std::string out, line;
    while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  }
  // torch::save's archive differs between identical runs; a resume that reads it is the test of it.
  if (ext == ".pt") return "optimizer state";
  return read_all(p);
}

// Every regular file under dir, by path relative to dir, with its comparable content.
std::map<std::string, std::string> snapshot(const fs::path& dir, bool with_temporaries = false) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).string();
    if (is_temporary(e.path())) {
      if (with_temporaries) files[rel] = "temporary";
      continue;
    }
    try {
      files[rel] = comparable(e.path());
    } catch (const std::exception& ex) {
      files[rel] = std::string("unreadable: ") + ex.what();
    }
  }
  return files;
}

size_t temporaries(const fs::path& dir) {
  size_t n = 0;
  if (fs::exists(dir))
    for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file() && is_temporary(e.path());
  return n;
}

// What a clean run writes: for each file, every version it holds at one point of the run.
using Versions = std::map<std::string, std::set<std::string>>;

// Each file found under its final name is whole: a clean run wrote the same at some point.
void expect_only_whole_files(const fs::path& dir, const Versions& clean, const std::string& what) {
  for (const auto& [rel, content] : snapshot(dir)) {
    const auto it = clean.find(rel);
    if (it == clean.end()) {
      ADD_FAILURE() << what << ": " << rel << " is not an output of a clean run";
    } else {
      EXPECT_TRUE(it->second.count(content)) << what << ": " << rel << " differs from the clean run's: half-written?";
    }
  }
}

std::string with_out(std::string args, const fs::path& out) {
  for (size_t at; (at = args.find("OUT")) != std::string::npos;) args.replace(at, 3, out.string());
  return args;
}

// One command of the test, with OUT for its output folder: how it runs, how a rerun after a fault
// runs, and the stages of a clean run whose outputs are all whole versions (a training run's
// checkpoint at step 2 is superseded at step 4, but a kill at step 4 leaves it).
struct Command {
  std::string name, args, rerun_args;
  std::vector<std::string> clean_stages;
};

std::string lfg4d() { return test::lfg4d_binary().string(); }

// A failed command says why in one line "lfg4d: error: PATH: ..." (its progress lines may precede it)
// and prints nothing that looks like a crash.
void expect_one_error_line(const std::string& output, const std::string& path, const std::string& what) {
  size_t errors = 0;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    errors += line.rfind("lfg4d: error: ", 0) == 0;
    EXPECT_EQ(line.find("terminate called"), std::string::npos) << what << ": " << output;
    EXPECT_EQ(line.find("frame #"), std::string::npos) << what << ": " << output;
  }
  EXPECT_EQ(errors, 1u) << what << ": " << output;
  EXPECT_NE(output.find("lfg4d: error: " + path), std::string::npos) << what << ": " << output;
}

// Exit status of the command under a file size limit; 128 + signal when a signal ended it.
int run_with_file_limit(const std::string& args, uint64_t bytes, bool ignore_xfsz, std::string* output) {
  const std::string line = std::string(ignore_xfsz ? "trap '' XFSZ; " : "") + "prlimit --fsize=" + std::to_string(bytes) +
                           " " + lfg4d() + " " + args;
  return test::run_command("sh -c \"" + line + "\"", output);
}

// Runs the command and sends SIGKILL as soon as a temporary file shows under out; false if it
// finished first.
bool killed_while_writing(const std::string& args, const fs::path& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl("/bin/sh", "sh", "-c", ("exec " + lfg4d() + " " + args).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (temporaries(out) > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return false;
}

class WriteFaultCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(test::scratch_dir("write_fault_cli"));
    std::string output;
    // 8 frames of the synthetic street, small: four prediction windows, eight fused frames.
    ASSERT_EQ(test::run_command(lfg4d() + " synth --seed 3 --frames 8 --frame-size 112x56 --out " + (*root_ / "clip").string(), &output), 0)
        << output;
    std::ofstream(*root_ / "train.json") << R"({
      "model": {"enc_embed_dim": 32, "enc_depth": 1, "enc_num_heads": 2, "enc_img_size": 56,
                "dec_embed_dim": 32, "dec_depth": 2, "dec_num_heads": 2,
                "head_dec_embed_dim": 32, "head_dec_depth": 1, "head_dec_num_heads": 2,
                "point_dec_out_dim": 32, "camera_dec_out_dim": 16, "segmentation_num_classes": 7, "motion_channels": 1},
      "input_width": 56, "input_height": 42, "observed": 2, "future": 0, "batch": 1, "threads": 1,
      "stages": [{"name": "all", "steps": 4}], "optimizer": {"lr": 0.002, "warmup_steps": 0},
      "data": {"validation_clips": 1, "max_start_frame": 5}, "checkpoint_every": 2, "validation_every": 2})";
  }
  static void TearDownTestSuite() { delete root_; }

  static std::vector<Command> commands() {
    const std::string clip = (*root_ / "clip").string(), config = (*root_ / "train.json").string();
    const std::string predict = "predict --input " + clip + "/clip.mp4 --max-frames 5 --threads 1 --out OUT/p.npz",
                      train = "train -q --config " + config + " --out OUT/w.safetensors";
    const std::string fuse = "fuse --pred " + clip + "/gt.npz --out OUT/scene";
    return {{"predict", predict, predict, {predict}},
            {"fuse", fuse, fuse, {fuse}},
            {"train", train, train + " --resume", {train + " --stop-after 2", train + " --resume"}}};
  }

  // Every version of every file a clean run of the command writes, and its final outputs; made once.
  struct Clean {
    Versions versions;
    std::map<std::string, std::string> final;
    uint64_t largest_file = 0;  // a file size limit at or above it cannot stop the command
  };
  static const Clean& clean(const Command& c) {
    static std::map<std::string, Clean> made;
    auto it = made.find(c.name);
    if (it == made.end()) {
      const fs::path out = *root_ / ("clean_" + c.name);
      Clean result;
      for (const std::string& stage : c.clean_stages) {
        std::string output;
        EXPECT_EQ(test::run_command(lfg4d() + " " + with_out(stage, out), &output), 0) << output;
        result.final = snapshot(out);
        for (const auto& [rel, content] : result.final) result.versions[rel].insert(content);
        for (const auto& e : fs::recursive_directory_iterator(out))
          if (e.is_regular_file()) result.largest_file = std::max<uint64_t>(result.largest_file, e.file_size());
      }
      EXPECT_FALSE(result.final.empty()) << c.name << " wrote nothing";
      it = made.emplace(c.name, std::move(result)).first;
    }
    return it->second;
  }

  // A rerun after a fault gives the clean outputs and clears the temporaries the fault left. A
  // training run killed before its first checkpoint has nothing to resume and runs again from the start.
  static void expect_rerun_recovers(const Command& c, const fs::path& out, const std::string& what) {
    std::string output;
    const bool nothing_to_resume = c.name == "train" && !fs::exists(out / "w.safetensors.train" / "state.json");
    const std::string args = with_out(nothing_to_resume ? c.args : c.rerun_args, out);
    EXPECT_EQ(test::run_command(lfg4d() + " " + args, &output), 0) << what << ": " << output;
    EXPECT_TRUE(snapshot(out) == clean(c).final) << what << ": the rerun's outputs differ from a clean run's";
    EXPECT_EQ(temporaries(out), 0u) << what << ": the rerun left temporary files";
  }

  static fs::path* root_;
};
fs::path* WriteFaultCli::root_ = nullptr;

TEST_F(WriteFaultCli, AFullDiskGivesOneLineAndKeepsOnlyWholeFiles) {
  for (const Command& c : commands()) {
    const Versions& whole = clean(c).versions;
    for (const uint64_t limit : {1u << 10, 1u << 16, 1u << 20}) {
      if (limit >= clean(c).largest_file) continue;
      const fs::path out = *root_ / ("full_" + c.name + "_" + std::to_string(limit));
      const std::string what = c.name + " with a " + std::to_string(limit) + "-byte disk";
      std::string output;
      EXPECT_EQ(run_with_file_limit(with_out(c.args, out), limit, true, &output), 1) << what << ": " << output;
      expect_one_error_line(output, out.string(), what);
      EXPECT_NE(output.find("write failed (disk full?)"), std::string::npos) << what << ": " << output;
      EXPECT_EQ(temporaries(out), 0u) << what << ": a failed write left its temporary file";
      expect_only_whole_files(out, whole, what);
      expect_rerun_recovers(c, out, what);
    }
  }
}

TEST_F(WriteFaultCli, AKillMidWriteLeavesOnlyWholeFilesAndARerunRecovers) {
  for (const Command& c : commands()) {
    const Versions& whole = clean(c).versions;
    for (const uint64_t limit : {1u << 10, 1u << 16, 1u << 20, 1u << 22}) {
      if (limit >= clean(c).largest_file) continue;
      const fs::path out = *root_ / ("kill_" + c.name + "_" + std::to_string(limit));
      const std::string what = c.name + " killed at a " + std::to_string(limit) + "-byte write";
      std::string output;
      EXPECT_EQ(run_with_file_limit(with_out(c.args, out), limit, false, &output), 128 + SIGXFSZ) << what << ": " << output;
      expect_only_whole_files(out, whole, what);
      expect_rerun_recovers(c, out, what);
    }
    const fs::path out = *root_ / ("sigkill_" + c.name);
    const std::string what = c.name + " sent SIGKILL while writing";
    EXPECT_TRUE(killed_while_writing(with_out(c.args, out), out)) << what << ": finished before a temporary file was seen";
    expect_only_whole_files(out, whole, what);
    expect_rerun_recovers(c, out, what);
  }
}

TEST_F(WriteFaultCli, AReadOnlyFolderGivesOneLineAndWritesNothing) {
  for (const Command& c : commands()) {
    const fs::path out = *root_ / ("readonly_" + c.name);
    fs::create_directories(out);
    // Root ignores permission bits, so as root the folder is a read-only tmpfs mount instead.
    const bool mounted = geteuid() == 0 && mount("tmpfs", out.c_str(), "tmpfs", MS_RDONLY, "size=64k") == 0;
    if (geteuid() == 0 && !mounted) GTEST_SKIP() << "running as root without permission to mount a read-only tmpfs";
    if (!mounted) fs::permissions(out, fs::perms::owner_read | fs::perms::owner_exec);
    std::string output;
    const int status = test::run_command(lfg4d() + " " + with_out(c.args, out), &output);
    const size_t files = snapshot(out, true).size();
    if (mounted) umount(out.c_str());
    else fs::permissions(out, fs::perms::owner_all);
    EXPECT_EQ(status, 1) << c.name << ": " << output;
    expect_one_error_line(output, out.string(), c.name + " into a read-only folder");
    EXPECT_EQ(files, 0u) << c.name << " wrote into a read-only folder";
  }
}

}  // namespace
}  // namespace lfg
