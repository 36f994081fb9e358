#pragma once
// A 4D splat scene as a sequence of 3DGS PLYs, one per time step, the way playcanvas/supersplat
// plays them (names end in the frame number, each file replaces the previous one) and
// hustvl/4DGaussians bakes them: the static splats plus every moving object placed at that time.
#include <filesystem>
#include <string>
#include <vector>

#include "splat/gaussian.h"

namespace lfg::splat {

struct SequenceFrame {
  int frame_index = 0;
  double time = 0;
};

// File name of one time step: frame_NNNN.ply (at least four digits).
std::string sequence_file_name(int frame_index);

// Writes DIR/frame_NNNN.ply for every frame, each atomically, then removes other frame_*.ply files an
// earlier export left in DIR (a player would load them with the rest); returns the paths in frame order.
std::vector<std::filesystem::path> write_ply_sequence(const std::filesystem::path& dir, const GaussianScene& scene,
                                                      const std::vector<SequenceFrame>& frames, int sh_degree = 3,
                                                      bool with_static = true);

}  // namespace lfg::splat
