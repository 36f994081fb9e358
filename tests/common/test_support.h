#pragma once
// Shared test helpers: where shared/ is, scratch folders, skipping when material is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace lfg::test {

// ../shared beside the checkout (override with LFG_SHARED_DIR in the environment).
std::filesystem::path shared_dir();
// A fresh, empty folder for one test, removed when the process exits normally.
std::filesystem::path scratch_dir(const std::string& name);
// The lfg4d binary built beside the tests.
std::filesystem::path lfg4d_binary();
// Runs a shell command line, returns its exit status and captures stdout+stderr.
int run_command(const std::string& command_line, std::string* output = nullptr);

}  // namespace lfg::test

// Skips the current test with a message when PATH does not exist.
#define LFG_REQUIRE_FILE(path)                                                        \
  do {                                                                                \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "absent: " << (path).string(); \
  } while (0)
