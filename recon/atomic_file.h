#pragma once
// Outputs are written to a temporary file beside the target and renamed into place on commit, so a
// failure never leaves a half-written file where the user expects a result.
#include <filesystem>
#include <fstream>
#include <string>

namespace lfg {

class AtomicFile {
 public:
  // Opens PATH.tmp-XXXX for binary writing; throws lfg::Error naming PATH when that is impossible.
  explicit AtomicFile(const std::filesystem::path& path);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  const std::filesystem::path& temp_path() const { return temp_; }
  // Flushes, checks for write errors and renames over the target; then removes the target's
  // temporaries left by writers that were killed (their process is gone).
  void commit();

 private:
  std::filesystem::path path_, temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Writes a whole buffer atomically.
void write_file_atomic(const std::filesystem::path& path, const std::string& bytes);

// Creates DIR (and parents) and checks that a file can be created in it; throws naming DIR otherwise.
void ensure_writable_dir(const std::filesystem::path& dir);

// Whether DIR is a folder (not a link to one) and it and the folders under it hold nothing but
// folders: what a command that failed before writing any output leaves behind.
bool holds_only_folders(const std::filesystem::path& dir);
// Removes DIR with the folders under it when holds_only_folders(DIR); a file or link anywhere keeps it all.
void remove_if_only_folders(const std::filesystem::path& dir);

}  // namespace lfg
