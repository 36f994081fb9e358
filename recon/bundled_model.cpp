#include "recon/bundled_model.h"

#include <system_error>

namespace lfg {
namespace fs = std::filesystem;

fs::path bundled_asset_path(const fs::path& relative) {
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  const fs::path source_tree = fs::path(LFG_ASSETS_DIR) / relative;
  if (!ec) {
    for (const fs::path& candidate : {exe_dir / "assets" / relative, exe_dir / ".." / "share" / "lfg4d" / relative})
      if (fs::exists(candidate, ec)) return candidate.lexically_normal();
  }
  return source_tree;
}

}  // namespace lfg
