// `lfg4d batch` end to end on six tiny synthetic clips (3 frames each, one window): killed after three
// clips and restarted it recomputes none of them; two shards run as two processes cover every clip
// once; the summaries parse as JSON and carry each clip's ATE against the gt.npz beside it.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <thread>

#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "tests/common/test_support.h"

using namespace lfg;
namespace fs = std::filesystem;

namespace {

constexpr int kClips = 6;

// Six folders of PNG frames, each with its ground truth (gt.npz) beside the frames.
fs::path make_clips(const fs::path& dir) {
  for (int i = 0; i < kClips; ++i) {
    SynthOptions o;
    o.seed = static_cast<uint64_t>(i + 1);
    o.frames = 3;
    o.width = 56;
    o.height = 28;
    o.threads = 1;
    const SynthClip clip = render_synthetic_clip(o);
    const fs::path folder = dir / ("clip" + std::to_string(i));
    fs::create_directories(folder);
    for (size_t f = 0; f < clip.frames.size(); ++f) {
      cv::Mat bgr;
      cv::cvtColor(clip.frames[f], bgr, cv::COLOR_RGB2BGR);
      cv::imwrite((folder / ("00000" + std::to_string(f) + ".png")).string(), bgr);
    }
    save_prediction(clip.gt, folder / "gt.npz");
  }
  return dir;
}

// Small and fast: one thread each, no splat exports (the scene folder is written, so ATE is scored).
const char* kRunOptions = "--fps 10 --no-export --threads 1";

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);  // throws, failing the test, when it is not JSON
}

std::set<std::string> finished_clips(const fs::path& out) {
  std::set<std::string> names;
  if (!fs::exists(out)) return names;
  for (const auto& e : fs::directory_iterator(out))
    if (fs::exists(e.path() / "batch_clip.json")) names.insert(e.path().filename().string());
  return names;
}

std::map<std::string, std::string> statuses(const nlohmann::json& summary) {
  std::map<std::string, std::string> s;
  for (const auto& c : summary["clips"]) s[c["name"].get<std::string>()] = c["status"].get<std::string>();
  return s;
}

}  // namespace

TEST(BatchCli, KilledAfterThreeClipsAndRestartedRecomputesNothingDone) {
  const fs::path dir = test::scratch_dir("batch_cli_resume");
  const fs::path clips = make_clips(dir / "clips"), out = dir / "out";
  const std::string command = test::lfg4d_binary().string() + " batch " + clips.string() + " --out " + out.string() +
                              " " + kRunOptions;

  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int log = open((dir / "first.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(log, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (finished_clips(out).size() < 3 && std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, nullptr, WNOHANG) == pid) FAIL() << "the batch ended before three clips were done";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  const std::set<std::string> done = finished_clips(out);
  ASSERT_GE(done.size(), 3u);
  ASSERT_LT(done.size(), static_cast<size_t>(kClips)) << "killed too late to test a restart";
  std::map<std::string, fs::file_time_type> written;
  for (const std::string& name : done) written[name] = fs::last_write_time(out / name / "prediction.npz");

  std::string output;
  ASSERT_EQ(test::run_command(command, &output), 0) << output;
  EXPECT_TRUE(test::no_library_lines(output));
  const nlohmann::json summary = read_json(out / "batch_summary.json");
  const auto status = statuses(summary);
  ASSERT_EQ(status.size(), static_cast<size_t>(kClips));
  for (const auto& [name, s] : status) {
    if (done.count(name)) EXPECT_EQ(s, "skipped") << name << " was done before the kill";
    else EXPECT_TRUE(s == "done" || s == "skipped") << name << ": " << s;  // skipped: finished, not yet moved
  }
  for (const auto& [name, time] : written)
    EXPECT_EQ(fs::last_write_time(out / name / "prediction.npz"), time) << name << " was recomputed";
  EXPECT_EQ(summary["failed"], 0);
  for (const auto& c : summary["clips"]) {
    EXPECT_FALSE(fs::exists(out / c["name"].get<std::string>() / "prediction.cache")) << "the prediction is stored once";
    EXPECT_EQ(c["frames"], 3) << c["name"];
    EXPECT_EQ(c["windows"], 1) << c["name"];
    EXPECT_TRUE(c["ate"].is_number()) << c["name"] << ": the gt.npz beside it scores the trajectory";
  }
  EXPECT_FALSE(fs::exists(out / ".partial"));
  EXPECT_NE(output.find("6 of 6 clips"), std::string::npos) << output;
}

TEST(BatchCli, TwoShardsAsTwoProcessesCoverEveryClipOnce) {
  const fs::path dir = test::scratch_dir("batch_cli_shards");
  const fs::path clips = make_clips(dir / "clips"), out = dir / "out";
  const std::string batch = test::lfg4d_binary().string() + " batch " + clips.string() + " --out " + out.string() + " " +
                            kRunOptions;
  // Shard 0 by flag, shard 1 from a Slurm array's environment, at the same time into the same folder.
  const std::string both = "(" + batch + " --shard 0/2 > " + (dir / "0.log").string() + " 2>&1 & a=$!; " +
                           "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 " + batch + " > " + (dir / "1.log").string() +
                           " 2>&1; b=$?; wait $a; exit $(( $? | b )))";
  std::string output;
  ASSERT_EQ(test::run_command(both, &output), 0) << output;
  std::map<std::string, int> seen;
  for (int shard = 0; shard < 2; ++shard) {
    const nlohmann::json summary = read_json(out / ("batch_summary.shard-" + std::to_string(shard) + "-of-2.json"));
    EXPECT_EQ(summary["shard"]["from"], shard == 0 ? "--shard" : "slurm");
    for (const auto& [name, status] : statuses(summary)) {
      ++seen[name];
      EXPECT_EQ(status, "done") << name;
    }
  }
  ASSERT_EQ(seen.size(), static_cast<size_t>(kClips));
  for (const auto& [name, count] : seen) EXPECT_EQ(count, 1) << name;
  EXPECT_EQ(finished_clips(out).size(), static_cast<size_t>(kClips));
}

namespace {

// Every file, folder and link under `root` with a checksum of its content (a link: its target).
std::map<std::string, std::string> tree_checksums(const fs::path& root) {
  std::map<std::string, std::string> sums;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string key = fs::relative(it->path(), root).string();
    if (it->is_symlink()) sums[key] = "link to " + fs::read_symlink(it->path()).string();
    else if (it->is_directory()) sums[key] = "folder";
    else {
      std::ifstream in(it->path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      sums[key] = std::to_string(bytes.size()) + " bytes, hash " + std::to_string(std::hash<std::string>{}(bytes));
    }
  }
  return sums;
}

}  // namespace

// Issue 32 (data loss): with --out the folder that held the clips, clip.mp4 and gt.npz were replaced
// by outputs, exit 0; a symlinked entry was replaced by an output folder; --out inside a clip filled
// the clip. Each is now refused before anything is written (usage, exit 2, one line naming --out),
// and every byte under the inputs' folder is as it was.
TEST(BatchCli, AnOutputAmongItsInputsIsRefusedAndEveryInputKept) {
  const fs::path dir = test::scratch_dir("batch_cli_out_among_inputs");
  const fs::path clips = make_clips(dir / "clips");
  std::ofstream(dir / "list.txt") << "clips/clip0\nclips/clip1\n";
  fs::create_directories(dir / "linked");
  fs::create_directory_symlink(clips / "clip2", dir / "linked" / "a");
  const auto before = tree_checksums(dir);
  const std::string bin = test::lfg4d_binary().string() + " batch ";
  for (const auto& [manifest, out] : std::vector<std::pair<fs::path, fs::path>>{
           {clips, clips},                       // the folder manifest itself
           {clips, clips / "clip0"},             // one of its clips
           {clips, clips / "clip0" / "out"},     // inside a clip
           {clips, dir},                         // holding every clip
           {dir / "list.txt", dir},              // holding the list and its clips
           {dir / "list.txt", clips / "clip1"},  // a listed clip
           {dir / "linked", dir / "linked"},     // a folder of links to clips
           {dir / "linked", dir / "linked" / "a"},
           {dir / "linked", clips / "clip2" / "x"}}) {  // inside the clip a link points to
    SCOPED_TRACE(manifest.string() + " --out " + out.string());
    std::string output;
    EXPECT_EQ(test::run_command(bin + manifest.string() + " --out " + out.string() + " " + kRunOptions, &output), 2) << output;
    EXPECT_EQ(output.rfind("lfg4d: error: --out " + out.string() + " ", 0), 0u) << output;
    EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << output;
    EXPECT_EQ(tree_checksums(dir), before) << "an input changed, or something was written among them";
  }
}
