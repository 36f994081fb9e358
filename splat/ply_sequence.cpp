#include "splat/ply_sequence.h"

#include <cstdio>
#include <regex>
#include <set>

#include "recon/atomic_file.h"
#include "splat/ply_3dgs.h"

namespace lfg::splat {

std::string sequence_file_name(int frame_index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.ply", frame_index);
  return name;
}

std::vector<std::filesystem::path> write_ply_sequence(const std::filesystem::path& dir, const GaussianScene& scene,
                                                      const std::vector<SequenceFrame>& frames, int sh_degree,
                                                      bool with_static) {
  ensure_writable_dir(dir);
  std::vector<std::filesystem::path> written;
  for (const SequenceFrame& frame : frames) {
    written.push_back(dir / sequence_file_name(frame.frame_index));
    write_3dgs_ply(written.back(), with_static ? scene.at_time(frame.time) : scene.dynamic_at_time(frame.time), sh_degree);
  }
  // Frames of an earlier export into the same folder would play as part of this sequence: remove them.
  const std::set<std::filesystem::path> current(written.begin(), written.end());
  const std::regex frame_name(R"(frame_\d+\.ply)");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, frame_name) && !current.count(entry.path()))
      std::filesystem::remove(entry.path());
  }
  return written;
}

}  // namespace lfg::splat
