#include "recon/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <system_error>

#include "recon/error.h"

namespace lfg {
namespace fs = std::filesystem;

namespace {
fs::path unique_temp_for(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  return path.string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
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

}  // namespace lfg
