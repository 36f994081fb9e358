#pragma once
// A prediction .npz read a frame at a time: its frames' windows, indices, times, poses and intrinsics
// at once, and one frame's per-pixel maps only when asked, from where they lie in the file. What the
// viewer holds of a scene folder's prediction.npz so that a long clip's (gigabytes) is never in memory
// whole. The maps must be stored (as lfg4d writes them); a deflated archive (numpy.savez_compressed)
// is refused, naming the file: load_prediction reads it whole. A frame's bytes are not checked against
// the member's CRC-32 (that needs the whole member); their sizes and shapes are.
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "recon/prediction.h"
#include "recon/zip_archive.h"

namespace lfg {

class PredictionFrames {
 public:
  // Throws lfg::Error naming PATH when it is no prediction (as load_prediction) or its maps are deflated.
  explicit PredictionFrames(const std::filesystem::path& path);

  int width() const { return width_; }
  int height() const { return height_; }
  // Every frame without its maps.
  const std::vector<PredictedFrame>& frames() const { return frames_; }
  // Frame K (an index into frames()) with every map the file has, read from it now. Any thread may ask.
  PredictedFrame frame(size_t k) const;

 private:
  struct Map {
    std::string dtype;
    uint64_t data_at = 0;    // the first frame's values in the file
    uint64_t per_frame = 0;  // values per frame
  };
  std::string where_;
  int width_ = 0, height_ = 0;
  std::vector<PredictedFrame> frames_;
  std::map<std::string, Map> maps_;  // by the archive's array name
  mutable std::mutex read_;          // one file position
  mutable ZipReader zip_;
};

}  // namespace lfg
