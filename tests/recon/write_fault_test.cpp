// Faults while writing (issue 17, item 4): a full disk, a process killed mid-write and a read-only
// folder, on AtomicFile (every output goes through it) and on the two-file scene folder: nothing
// half-written is ever found under the final name, and a rerun recovers. The same faults on whole
// commands are in tests/app/write_fault_cli_test.cpp.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>

#include "recon/atomic_file.h"
#include "recon/fusion/scene_io.h"
#include "recon/npz.h"
#include "tests/common/test_support.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;

// Runs body in a child process and returns its wait status.
template <class Body>
int in_child(Body body) {
  const pid_t pid = fork();
  if (pid == 0) {
    body();
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// Leftover temporary files beside a target (PATH.tmp-*).
size_t temp_files(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".tmp-") != std::string::npos;
  return n;
}

void write_array(const fs::path& path, float value, size_t count = 1 << 18) {
  NpzWriter w;
  w.add<float>("a", {static_cast<int64_t>(count)}, std::vector<float>(count, value));
  w.write(path);
}

float first_value(const fs::path& path) { return read_npz(path).at("a").values<float>()[0]; }

TEST(WriteFault, FullDiskKeepsTheOldFileAndLeavesNoTemporary) {
  // A file size limit (RLIMIT_FSIZE) stands in for a full disk: writes past it fail with EFBIG.
  const fs::path dir = test::scratch_dir("fault_full"), path = dir / "p.npz";
  write_array(path, 1.0f);
  const int status = in_child([&] {
    const rlimit limit{64 << 10, 64 << 10};
    setrlimit(RLIMIT_FSIZE, &limit);
    std::signal(SIGXFSZ, SIG_IGN);
    try {
      write_array(path, 2.0f);  // 1 MB
    } catch (const Error& e) {
      _exit(std::string(e.what()).find("write failed (disk full?)") != std::string::npos ? 3 : 4);
    }
    _exit(5);
  });
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 3) << "3: the write failed with the disk-full message";
  EXPECT_EQ(first_value(path), 1.0f) << "the previous file is intact";
  EXPECT_EQ(temp_files(dir), 0u);
  write_array(path, 2.0f);  // the rerun, with space, recovers
  EXPECT_EQ(first_value(path), 2.0f);
}

TEST(WriteFault, AKilledWriteIsNeverTakenForAWholeFile) {
  const fs::path dir = test::scratch_dir("fault_kill"), path = dir / "p.npz";
  const int status = in_child([&] {
    AtomicFile file(path);
    const std::string half(100000, 'x');
    file.stream().write(half.data(), static_cast<std::streamsize>(half.size()));
    file.stream().flush();
    raise(SIGKILL);  // no destructor, no cleanup: as `kill -9` mid-write
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  EXPECT_FALSE(fs::exists(path)) << "the half-written bytes stay under the temporary name";
  EXPECT_EQ(temp_files(dir), 1u);
  write_array(path, 3.0f);
  EXPECT_EQ(first_value(path), 3.0f);
}

TEST(WriteFault, AWriteRemovesOnlyTheTemporariesOfWritersThatAreGone) {
  const fs::path dir = test::scratch_dir("fault_orphans"), path = dir / "p.npz";
  const pid_t gone = fork();
  if (gone == 0) _exit(0);
  waitpid(gone, nullptr, 0);  // a process id that no process has any more
  const fs::path orphan = path.string() + ".tmp-" + std::to_string(gone) + "-0",
                 live = path.string() + ".tmp-1-0",  // init runs as long as the machine does
      other = dir / ("q.npz.tmp-" + std::to_string(gone) + "-0");  // another target's: not ours to judge
  for (const fs::path& p : {orphan, live, other}) std::ofstream(p) << "half";
  write_array(path, 1.0f, 4);
  EXPECT_FALSE(fs::exists(orphan)) << "a killed writer's temporary is cleared by the next write";
  EXPECT_TRUE(fs::exists(live)) << "a running writer's temporary is kept";
  EXPECT_TRUE(fs::exists(other));
}

TEST(WriteFault, AKilledSceneWriteLeavesNoDescriptionBesideNewArrays) {
  // scene.json is removed before scene.npz is replaced and written after it: killed in between, the
  // folder is no scene rather than an old description with new arrays.
  const fs::path dir = test::scratch_dir("fault_scene") / "scene";
  Scene4D scene;
  scene.static_cloud.push_back({1, 2, 3}, {10, 20, 30}, 0, 0.5f);
  fusion::save_scene(scene, dir);
  const int status = in_child([&] {
    const rlimit limit{1 << 10, 1 << 10};  // scene.npz (a few kB) cannot be written
    setrlimit(RLIMIT_FSIZE, &limit);
    std::signal(SIGXFSZ, SIG_DFL);  // the default action kills the writer mid-write
    Scene4D bigger = scene;
    for (int i = 0; i < 1000; ++i) bigger.static_cloud.push_back({float(i), 0, 0}, {1, 1, 1}, 0, 1.0f);
    fusion::save_scene(bigger, dir);
  });
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGXFSZ);
  EXPECT_FALSE(fs::exists(dir / "scene.json"));
  EXPECT_THROW(fusion::load_scene(dir), Error);
  fusion::save_scene(scene, dir);  // the rerun recovers
  EXPECT_EQ(fusion::load_scene(dir).static_cloud.size(), 1u);
}

TEST(WriteFault, AReadOnlyFolderGivesANamedError) {
  const fs::path dir = test::scratch_dir("fault_readonly") / "ro";
  fs::create_directories(dir);
  // Root ignores permission bits, so as root the folder is a read-only tmpfs mount instead.
  const bool mounted = geteuid() == 0 && mount("tmpfs", dir.c_str(), "tmpfs", MS_RDONLY, "size=64k") == 0;
  if (geteuid() == 0 && !mounted) GTEST_SKIP() << "running as root without permission to mount a read-only tmpfs";
  if (!mounted) fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  const fs::path path = dir / "p.npz";
  std::string message;
  try {
    write_array(path, 1.0f, 4);
  } catch (const Error& e) {
    message = e.what();
  }
  if (mounted) umount(dir.c_str());
  else fs::permissions(dir, fs::perms::owner_all);
  EXPECT_TRUE(test::clean_file_message(message, path.string()));
  EXPECT_NE(message.find("cannot create file"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
}  // namespace lfg
