#pragma once
// Shared test helpers: where shared/ is, scratch folders, skipping when material is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "recon/error.h"

namespace lfg::test {

// ../shared beside the checkout (override with LFG_SHARED_DIR in the environment).
std::filesystem::path shared_dir();
// A fresh, empty folder for one test, removed when the process exits normally.
std::filesystem::path scratch_dir(const std::string& name);
// The lfg4d binary built beside the tests.
std::filesystem::path lfg4d_binary();
// Runs a shell command line, returns its exit status and captures stdout+stderr.
int run_command(const std::string& command_line, std::string* output = nullptr);
// A synthetic street clip at 10 Hz: `lfg4d synth --seed SEED --frames FRAMES --hz 10 --frame-size SIZE` into
// DIR/clip; returns DIR/clip/clip.mp4. A failed command fails the test.
std::filesystem::path synthetic_clip(const std::filesystem::path& dir, int seed, int frames,
                                     const std::string& size = "224x126");
// A ground-truth scene of the synthetic street: `lfg4d synth --seed SEED --frames FRAMES --frame-size SIZE`
// into DIR/clip, then `lfg4d fuse --no-export FUSE_FLAGS` of its gt.npz into DIR/scene, which it
// returns. A failed command fails the test (the folder is then missing).
std::filesystem::path fused_synthetic_scene(const std::filesystem::path& dir, int seed, int frames,
                                            const std::string& size, const std::string& fuse_flags = "");

// What a hostile input must get: one printable line that starts with "PATH: " and says what is
// wrong in under 300 characters (no raw bytes, no library internals such as "stoul").
::testing::AssertionResult clean_file_message(const std::string& message, const std::string& path);
// What a command prints must be lfg4d's own words: no glog line (Ceres, c10d), no FFmpeg, libpng,
// OpenCV or TorchScript text.
::testing::AssertionResult no_library_lines(const std::string& output);
// Calls fn, which must throw lfg::Error with a clean_file_message naming path; returns the message.
template <class Fn>
std::string expect_file_error(Fn&& fn, const std::string& path);

template <class Fn>
std::string expect_file_error(Fn&& fn, const std::string& path) {
  try {
    fn();
  } catch (const lfg::Error& e) {
    EXPECT_TRUE(clean_file_message(e.what(), path));
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-lfg::Error: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "did not throw for " << path;
  return "";
}

}  // namespace lfg::test

// Skips the current test with a message when PATH does not exist.
#define LFG_REQUIRE_FILE(path)                                                        \
  do {                                                                                \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "absent: " << (path).string(); \
  } while (0)
