#include "recon/camera_calibration.h"

#include <fstream>
#include <sstream>
#include <vector>

#include "recon/error.h"

namespace lfg {
namespace fs = std::filesystem;

Intrinsics parse_intrinsics(const std::string& text) {
  std::stringstream in(text);
  std::vector<double> v;
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw Error("--intrinsics: '" + item + "' is not a number (expected fx,fy,cx,cy in pixels)");
    }
  }
  if (v.size() != 4) throw Error("--intrinsics takes four numbers fx,fy,cx,cy, not '" + text + "'");
  if (!(v[0] > 0 && v[1] > 0)) throw Error("--intrinsics: focal lengths must be positive");
  return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]), static_cast<float>(v[3])};
}

Intrinsics read_projection_calib(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw file_error(file.string(), "cannot be read");
  std::string line;
  while (std::getline(in, line) && line.find_first_not_of(" \t\r") == std::string::npos) {
  }
  if (const size_t colon = line.find(':'); colon != std::string::npos && colon < 8) line = line.substr(colon + 1);
  std::stringstream numbers(line);
  std::vector<double> p;
  double x;
  while (p.size() < 13 && numbers >> x) p.push_back(x);
  if (p.size() != 12) throw file_error(file.string(), "first line is not a 3x4 projection matrix (12 numbers)");
  const Intrinsics k{static_cast<float>(p[0]), static_cast<float>(p[5]), static_cast<float>(p[2]), static_cast<float>(p[6])};
  if (!k.valid()) throw file_error(file.string(), "projection matrix has no positive focal lengths");
  return k;
}

fs::path find_calib_beside(const fs::path& folder) {
  for (const fs::path& candidate : {folder / "calib.txt", folder.parent_path() / "calib.txt"})
    if (fs::is_regular_file(candidate)) return candidate;
  return {};
}

}  // namespace lfg
