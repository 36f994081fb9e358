#include "recon/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <system_error>

#include "recon/error.h"

namespace lfg {
namespace fs = std::filesystem;

namespace {
constexpr const char* kTempMark = ".tmp-";

// PATH.tmp-PID-N: the writer's process id lets a later writer tell a killed writer's leftovers from
// a live one's file.
fs::path unique_temp_for(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.string() + kTempMark + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

// Removes PATH's temporaries whose writer no longer runs (killed mid-write), so a rerun after a
// crash leaves the folder as a clean run does. A live writer's temporary is left alone.
void remove_orphaned_temps(const fs::path& path) {
  const std::string prefix = path.filename().string() + kTempMark;
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* rest = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &rest, 10);
    if (pid <= 0 || *rest != '-' || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove(it->path(), ignored);
    }
  }
}
}  // namespace

AtomicFile::AtomicFile(const fs::path& path) : path_(path), temp_(unique_temp_for(path)) {
  if (path_.has_parent_path() && !fs::is_directory(path_.parent_path()))
    throw file_error(path_.string(), "folder " + path_.parent_path().string() + " does not exist");
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw file_error(path_.string(), "cannot create file (is the folder writable?)");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw file_error(path_.string(), "write failed (disk full?)");
  out_.close();
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) throw file_error(path_.string(), "cannot move the finished file into place: " + ec.message());
  committed_ = true;
  remove_orphaned_temps(path_);
}

void write_file_atomic(const fs::path& path, const std::string& bytes) {
  AtomicFile file(path);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.commit();
}

void ensure_writable_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw file_error(dir.string(), "cannot create output folder" + (ec ? ": " + ec.message() : ""));
  if (::access(dir.c_str(), W_OK) != 0) throw file_error(dir.string(), "output folder is not writable");
}

bool holds_only_folders(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_symlink(dir, ec) || !fs::is_directory(dir, ec)) return false;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_symlink() || !it->is_directory()) return false;
  return !ec;
}

void remove_if_only_folders(const fs::path& dir) {
  std::error_code ec;
  if (holds_only_folders(dir)) fs::remove_all(dir, ec);
}

}  // namespace lfg
