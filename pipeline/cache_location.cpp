#include "pipeline/cache_location.h"

#include <cstdlib>
#include <functional>
#include <iomanip>
#include <sstream>
#include <string>

namespace lfg::pipeline {
namespace fs = std::filesystem;

fs::path default_predict_cache_root() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const fs::path root = xdg && *xdg ? fs::path(xdg) : home && *home ? fs::path(home) / ".cache" : fs::temp_directory_path();
  return root / "lfg4d" / "predict";
}

fs::path predict_cache_dir(const fs::path& clip, const fs::path& cache_root) {
  std::error_code ec;
  const fs::path absolute = fs::weakly_canonical(clip, ec);
  std::ostringstream name;
  name << clip.stem().string() << "-" << std::hex << std::setw(16) << std::setfill('0')
       << std::hash<std::string>{}(absolute.string());
  return cache_root / name.str();
}

}  // namespace lfg::pipeline
