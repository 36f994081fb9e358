#include "app/commands.h"

namespace lfg::app {

void add_synth(CLI::App& root) {
  auto* cmd = root.add_subcommand("synth", "Render a seeded synthetic driving clip with exact ground truth (clip.mp4, gt.npz)");
  static int seed = 0, frames = 60;
  static double hz = 10;
  static std::string size = "518x294", out;
  static bool png = false;
  cmd->add_option("--seed", seed, "World seed")->capture_default_str();
  cmd->add_option("--frames", frames, "Number of frames")->capture_default_str();
  cmd->add_option("--hz", hz, "Frame rate")->capture_default_str();
  cmd->add_option("--size", size, "Frame size WxH (multiples of 14)")->capture_default_str();
  cmd->add_option("--out", out, "Output folder")->required();
  cmd->add_flag("--png", png, "Also write PNG frames");
  cmd->callback([] { not_built("synth"); });
}

}  // namespace lfg::app
