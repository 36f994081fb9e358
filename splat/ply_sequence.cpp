#include "splat/ply_sequence.h"

#include <cstdio>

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
  return written;
}

}  // namespace lfg::splat
