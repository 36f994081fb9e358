#include "app/unique_stems.h"

#include <filesystem>
#include <map>

namespace lfg::app {

std::vector<std::string> unique_stems(const std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  std::map<std::string, int> uses;
  for (const std::string& p : paths) ++uses[fs::path(p).stem().string()];
  std::vector<std::string> out;
  for (size_t i = 0; i < paths.size(); ++i) {
    const std::string stem = fs::path(paths[i]).stem().string();
    out.push_back(uses[stem] > 1 ? stem + "-" + std::to_string(i) : stem);
  }
  return out;
}

}  // namespace lfg::app
