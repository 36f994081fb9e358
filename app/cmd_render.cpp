#include "app/commands.h"

namespace lfg::app {

void add_render(CLI::App& root) {
  auto* cmd = root.add_subcommand("render", "Render a fused scene headlessly from a camera to a PNG");
  static std::string scene, camera = "frame:0", size = "1280x720", out;
  static double time = 0;
  cmd->add_option("--scene", scene, "Scene folder (from fuse or run)")->required();
  cmd->add_option("--time", time, "Time in seconds");
  cmd->add_option("--camera", camera, "frame:K | orbit:AZ,EL,DIST | FILE.json")->capture_default_str();
  cmd->add_option("--size", size, "Image size WxH")->capture_default_str();
  cmd->add_option("--out", out, "Output PNG")->required();
  cmd->callback([] { not_built("render"); });
}

}  // namespace lfg::app
