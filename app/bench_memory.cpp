// `lfg4d bench memory`: peak memory of `lfg4d run` and of the viewer's loading path (`lfg4d view DIR
// --screenshot`, offscreen) against the clip's length, the shortest length the baseline of the same run.
// Each measurement is a child process of this binary, so its peak resident set (wait4's ru_maxrss) is
// that command's alone. The clip is a short synthetic drive looped to each length (as the looped
// highway clip is): what grows with the clip's length is what is measured, not the street.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/bench.h"
#include "app/commands.h"
#include "app/number_checks.h"
#include "pipeline/clip_parts.h"
#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/synth/world.h"
#include "recon/video_writer.h"

extern char** environ;

namespace lfg::app {
namespace {

namespace fs = std::filesystem;

struct BenchMemoryOptions {
  std::string minutes = "1,2";
  int loop_frames = 100;
  double hz = 10;
  std::string size = "518x294";
  std::string work;
  bool no_view = false;
  int part_frames = pipeline::kDefaultPartFrames;
};

std::vector<double> parse_minutes(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double m = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !(m > 0)) throw Error("--minutes: '" + item + "' is not a positive number");
    if (!out.empty() && m <= out.back()) throw Error("--minutes: lengths must increase (" + text + ")");
    out.push_back(m);
  }
  if (out.size() < 2) throw Error("--minutes: give at least two lengths, the first the baseline (" + text + ")");
  return out;
}

// Runs this binary with ARGS, its output into LOG; returns its peak resident set in bytes. Throws when it fails.
double peak_of_child(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  std::string self = fs::read_symlink("/proc/self/exe").string();
  argv.push_back(self.data());
  std::vector<std::string> held = args;
  for (auto& a : held) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&io, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, self.c_str(), &io, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  if (rc != 0) throw Error("bench memory: cannot start " + self);
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw file_error(log.string(), "lfg4d " + args.front() + " failed (its output is in this file)");
  return 1024.0 * usage.ru_maxrss;  // Linux reports kilobytes
}

// The synthetic drive of LOOP frames, repeated into a clip of FRAMES frames at HZ.
void write_looped_clip(const std::vector<cv::Mat>& loop, int frames, double hz, const fs::path& path) {
  H264Writer video(path, loop.front().cols, loop.front().rows, hz);
  for (int i = 0; i < frames; ++i) video.write(loop[i % loop.size()]);
  video.finish();
  video.commit();
}

void run_bench_memory(const BenchMemoryOptions& o) {
  const std::vector<double> minutes = parse_minutes(o.minutes);
  const Size size = parse_size(o.size, "--frame-size");
  // A folder of its own is removed length by length (a 10-minute clip's outputs are tens of gigabytes)
  // and at the end; one given with --work keeps everything.
  const bool keep = !o.work.empty();
  const fs::path work = keep ? fs::path(o.work) : fs::temp_directory_path() / ("lfg4d-bench-memory-" + std::to_string(getpid()));
  ensure_writable_dir(work);
  SynthOptions synth;
  synth.frames = o.loop_frames;
  synth.hz = o.hz;
  synth.width = size.width;
  synth.height = size.height;
  const std::vector<cv::Mat> loop = render_synthetic_clip(synth).frames;  // the ground truth is not kept
  std::printf("bench memory: a %d-frame synthetic drive at %dx%d looped to %s minutes at %g Hz, in %s\n", o.loop_frames,
              size.width, size.height, o.minutes.c_str(), o.hz, work.string().c_str());
  std::printf("  %8s %7s %14s %14s %16s %16s\n", "minutes", "frames", "run peak", "view peak", "run growth", "view growth");
  double run0 = 0, view0 = 0;
  for (size_t i = 0; i < minutes.size(); ++i) {
    const int frames = static_cast<int>(minutes[i] * 60 * o.hz + 0.5);
    const std::string name = "clip-" + std::to_string(frames);
    const fs::path clip = work / (name + ".mp4"), out = work / name;
    write_looped_clip(loop, frames, o.hz, clip);
    const double run = peak_of_child({"run", clip.string(), "--out", out.string(), "--hz", std::to_string(o.hz),
                                      "--part-frames", std::to_string(o.part_frames)},
                                     work / (name + ".run.log"));
    // The viewer opens at the clip's last second: a clip in parts loads its first part, then its last.
    const double last_second = std::max(0.0, minutes[i] * 60 - 1);
    const double view = o.no_view ? 0
                                  : peak_of_child({"view", out.string(), "--screenshot", (work / (name + ".png")).string(),
                                                   "--gl", "osmesa", "--frames", "3", "--time", std::to_string(last_second)},
                                                  work / (name + ".view.log"));
    if (!keep) {
      fs::remove_all(out);
      fs::remove(clip);
    }
    if (i == 0) {
      run0 = run;
      view0 = view;
      std::printf("  %8.2f %7d %11.0f MB %11.0f MB %16s %16s\n", minutes[i], frames, run / 1e6, view / 1e6, "(baseline)", "(baseline)");
      std::fflush(stdout);  // a length takes minutes: each line as it is measured
      continue;
    }
    // Growth per minute of clip beyond the baseline's length (the goal: at most 50 MB).
    const double span = minutes[i] - minutes[0];
    std::printf("  %8.2f %7d %11.0f MB %11.0f MB %10.0f MB/min %10.0f MB/min\n", minutes[i], frames, run / 1e6, view / 1e6,
                (run - run0) / 1e6 / span, (view - view0) / 1e6 / span);
    std::fflush(stdout);
  }
  if (!keep) fs::remove_all(work);
}

}  // namespace

void add_bench_memory(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("memory", "Peak memory of run and of the viewer's loading against the clip's length");
  auto o = std::make_shared<BenchMemoryOptions>();
  cmd->add_option("--minutes", o->minutes, "Clip lengths in minutes, increasing; the first is the baseline")->capture_default_str();
  cmd->add_option("--loop-frames", o->loop_frames, "Frames of the synthetic drive that is looped")
      ->capture_default_str()
      ->check(positive_number());
  cmd->add_option("--hz", o->hz, "Frame rate of the clips")->capture_default_str()->check(number_in(1.0, 60.0));
  cmd->add_option("--frame-size", o->size, "Frame size WxH")->capture_default_str();
  cmd->add_option("--work", o->work, "Keep the clips, outputs and logs in this folder (default: a new one in the system's temporary folder, removed as it goes)");
  cmd->add_flag("--no-view", o->no_view, "Measure run only");
  cmd->add_option("--part-frames", o->part_frames, "run's --part-frames (0: every clip one scene, the way before parts)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] { run_bench_memory(*o); });
}

}  // namespace lfg::app
