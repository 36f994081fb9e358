#include "app/commands.h"

namespace lfg::app {

void add_view(CLI::App& root) {
  auto* cmd = root.add_subcommand("view", "Open the interactive 4D viewer on a clip, a scene folder or a prediction");
  static std::string input, screenshot;
  static int frames = 0;
  cmd->add_option("input", input, "Clip, scene folder or prediction .npz");
  cmd->add_option("--screenshot", screenshot, "Render --frames frames, write the last one here and quit");
  cmd->add_option("--frames", frames, "Frames to render before the screenshot");
  cmd->callback([] { not_built("view"); });
}

}  // namespace lfg::app
