#include "tests/common/test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <regex>

namespace lfg::test {
namespace fs = std::filesystem;

fs::path shared_dir() {
  if (const char* env = std::getenv("LFG_SHARED_DIR")) return env;
  return LFG_SHARED_DIR;
}

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("lfg4d-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  static const bool cleanup_registered = [] {
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("lfg4d-test-" + std::to_string(::getpid())), ec);
    });
    return true;
  }();
  (void)cleanup_registered;
  return dir;
}

fs::path lfg4d_binary() { return fs::path(LFG_BINARY_DIR) / "lfg4d"; }

int run_command(const std::string& command_line, std::string* output) {
  FILE* pipe = ::popen((command_line + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  std::string text;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) text.append(buffer, n);
  const int status = ::pclose(pipe);
  if (output) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::filesystem::path synthetic_clip(const std::filesystem::path& dir, int seed, int frames, const std::string& size) {
  std::string output;
  EXPECT_EQ(run_command(lfg4d_binary().string() + " synth --seed " + std::to_string(seed) + " --frames " +
                            std::to_string(frames) + " --hz 10 --frame-size " + size + " --out " + (dir / "clip").string(),
                        &output),
            0)
      << output;
  return dir / "clip" / "clip.mp4";
}

std::filesystem::path fused_synthetic_scene(const std::filesystem::path& dir, int seed, int frames,
                                            const std::string& size, const std::string& fuse_flags) {
  const std::string bin = lfg4d_binary().string();
  std::string output;
  EXPECT_EQ(run_command(bin + " synth --seed " + std::to_string(seed) + " --frames " + std::to_string(frames) +
                            " --frame-size " + size + " --out " + (dir / "clip").string(),
                        &output),
            0)
      << output;
  EXPECT_EQ(run_command(bin + " fuse --no-export " + fuse_flags + " --pred " + (dir / "clip" / "gt.npz").string() + " --out " +
                            (dir / "scene").string(),
                        &output),
            0)
      << output;
  return dir / "scene";
}

::testing::AssertionResult clean_file_message(const std::string& message, const std::string& path) {
  if (message.compare(0, path.size() + 2, path + ": ") != 0)
    return ::testing::AssertionFailure() << "does not start with '" << path << ": ': " << message;
  if (message.size() >= 300) return ::testing::AssertionFailure() << message.size() << " characters: " << message;
  for (unsigned char c : message)
    if (c < 0x20 || c >= 0x7f) return ::testing::AssertionFailure() << "holds byte " << int(c) << ": " << message;
  for (const char* internal : {"stoul", "stoll", "stoi", "_M_range_check", "max_size()", "json.exception", "Exception raised"})
    if (message.find(internal) != std::string::npos)
      return ::testing::AssertionFailure() << "leaks '" << internal << "': " << message;
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult no_library_lines(const std::string& output) {
  // glog's "E1224 05:33:32.123456  4242 socket.cpp:860] ..." (Ceres, c10d; glog 0.6 writes the year
  // too: "E20261224 ..."), c10's own "[W socket.cpp:601]" when built without glog, and the other
  // libraries' own words.
  static const std::regex glog_line("(^|\n)([IWEF][0-9]{4}([0-9]{4})? [0-9:.]+ +[0-9]+ |\\[[IWEF] )[^ ]+:[0-9]+\\] ");
  if (std::regex_search(output, glog_line)) return ::testing::AssertionFailure() << "a glog line reached the output:\n" << output;
  for (const char* raw : {"InitGoogleLogging", "moov atom", "libpng", "Traceback", "[OPENCV:FFMPEG", "[ WARN:", "[ERROR:"})
    if (output.find(raw) != std::string::npos)
      return ::testing::AssertionFailure() << "'" << raw << "' reached the output:\n" << output;
  return ::testing::AssertionSuccess();
}

}  // namespace lfg::test
