#include "recon/bundled_model.h"

#include <system_error>

namespace lfg {
namespace fs = std::filesystem;

fs::path bundled_model_path() {
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  const fs::path source_tree = fs::path(LFG_ASSETS_DIR) / kBundledModelFile;
  if (!ec) {
    for (const fs::path& candidate :
         {exe_dir / "assets" / kBundledModelFile, exe_dir / ".." / "share" / "lfg4d" / kBundledModelFile})
      if (fs::exists(candidate, ec)) return candidate.lexically_normal();
  }
  return source_tree;
}

}  // namespace lfg
