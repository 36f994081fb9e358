#include "app/commands.h"

namespace lfg::app {

void add_predict(CLI::App& root) {
  auto* cmd = root.add_subcommand("predict", "Run the LFG / pi3 model over a clip in windows and write predictions (.npz)");
  static std::string model, input, out, size;
  static double hz = 0;
  static int observed = 3, future = 3, threads = 0;
  cmd->add_option("--model", model, "Weights (.safetensors)")->required();
  cmd->add_option("--input", input, "Video file or folder of frames")->required();
  cmd->add_option("--out", out, "Output prediction .npz")->required();
  cmd->add_option("--hz", hz, "Sampling rate (0 = every frame)");
  cmd->add_option("--observed", observed, "Observed frames per window (N)")->capture_default_str();
  cmd->add_option("--future", future, "Future frames per window (M)")->capture_default_str();
  cmd->add_option("--size", size, "Network input size WxH (default: the checkpoint's rule)");
  cmd->add_option("--threads", threads, "CPU threads (0 = all cores)");
  cmd->callback([] { not_built("predict"); });
}

}  // namespace lfg::app
