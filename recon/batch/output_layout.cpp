#include "recon/batch/output_layout.h"

#include <system_error>

namespace lfg::batch {
namespace fs = std::filesystem;

bool is_batch_clip_folder(const fs::path& dir) {
  std::error_code ec;
  return !fs::is_symlink(dir, ec) && fs::is_directory(dir, ec) && fs::is_regular_file(dir / kClipRecordName, ec);
}

bool is_batch_output_folder(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_symlink(dir, ec) || !fs::is_directory(dir, ec)) return false;
  if (fs::is_directory(dir / kPartialFolderName, ec)) return true;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("batch_summary", 0) == 0 && it->path().extension() == ".json") return true;
  }
  return false;
}

}  // namespace lfg::batch
