#include "recon/batch/fingerprint.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <vector>

#include "recon/camera_calibration.h"
#include "recon/error.h"

namespace lfg::batch {
namespace fs = std::filesystem;

namespace {

// 64-bit FNV-1a: not cryptographic, it only has to tell a changed input from an unchanged one.
class Fnv1a {
 public:
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < n; ++i) hash_ = (hash_ ^ p[i]) * 1099511628211ull;
  }
  void add(const std::string& text) {
    add(text.data(), text.size());
    add("\0", 1);  // so "ab"+"c" differs from "a"+"bc"
  }
  void add_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw file_error(path.string(), "cannot be read");
    add(path.filename().string());
    std::vector<char> buffer(1 << 20);
    while (in) {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      add(buffer.data(), static_cast<size_t>(in.gcount()));
    }
    if (in.bad()) throw file_error(path.string(), "read failed");
  }
  std::string hex() const {
    std::ostringstream s;
    s << std::hex << hash_;
    return s.str();
  }

 private:
  uint64_t hash_ = 1469598103934665603ull;
};

}  // namespace

std::string clip_fingerprint(const ClipEntry& clip, const std::string& weights, const std::string& options) {
  Fnv1a h;
  h.add(std::string(LFG_VERSION));
  h.add(weights);
  h.add(options);
  std::vector<fs::path> inputs;
  if (fs::is_directory(clip.source)) {
    for (const auto& e : fs::directory_iterator(clip.source))
      if (e.is_regular_file()) inputs.push_back(e.path());
    std::sort(inputs.begin(), inputs.end());
    if (const fs::path calib = find_calib_beside(clip.source); !calib.empty() && calib.parent_path() != clip.source)
      inputs.push_back(calib);
  } else {
    inputs.push_back(clip.source);
  }
  if (!clip.ground_truth.empty() && std::find(inputs.begin(), inputs.end(), clip.ground_truth) == inputs.end())
    inputs.push_back(clip.ground_truth);
  for (const fs::path& input : inputs) h.add_file(input);
  return h.hex();
}

}  // namespace lfg::batch
