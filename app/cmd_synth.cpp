// `lfg4d synth`: renders a seeded synthetic driving clip with exact ground truth.

#include <chrono>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/number_checks.h"
#include "recon/atomic_file.h"
#include "recon/model/model_config.h"
#include "recon/network_view.h"
#include "recon/synth/synth_output.h"
#include "recon/synth/world.h"

namespace lfg::app {
namespace {

struct SynthCommand {
  uint64_t seed = 0;
  int frames = 60;
  double hz = 10;
  std::string size = "518x294";
  std::string out;
  bool png = false, vary_camera = false, vary_light = false;
};

// The model works on patches (pi3's 14 pixels), so clips are made in sizes it can take without
// resizing. Returns what is wrong with a --frame-size value, or an empty string.
std::string frame_size_problem(const std::string& text) {
  try {
    const Size s = parse_size(text, "--frame-size");
    return patch_size_problem({s.width, s.height}, ModelConfig{}.patch);
  } catch (const CLI::ValidationError&) {
    return "'" + text + "' is not WIDTHxHEIGHT (for example 518x294)";
  }
}

}  // namespace

void add_synth(CLI::App& root) {
  auto* cmd = root.add_subcommand("synth", "Render a seeded synthetic driving clip with exact ground truth (clip.mp4, gt.npz)");
  auto opt = std::make_shared<SynthCommand>();
  cmd->add_option("--seed", opt->seed, "World seed (same seed, same clip, byte for byte)")->capture_default_str();
  cmd->add_option("--frames", opt->frames, "Number of frames")->capture_default_str()->check(number_in(1, 1000000));
  cmd->add_option("--hz", opt->hz, "Frame rate (frames per second)")->capture_default_str()->check(number_in(0.001, 1000.0));
  cmd->add_option("--frame-size", opt->size, "Frame size WxH (multiples of 14)")
      ->capture_default_str()
      ->check(CLI::Validator([](std::string& text) { return frame_size_problem(text); }, "WxH"));
  cmd->add_option("--out", opt->out, "Output folder (created if missing)")->required();
  cmd->add_flag("--png", opt->png, "Also write PNG frames to OUT/frames/");
  cmd->add_flag("--vary-camera", opt->vary_camera,
                "A camera drawn from the seed: horizontal field of view 60-95 degrees, 1.2-2.0 m up, pitch 1 up to 5 down "
                "(default: 75 degrees, 1.55 m, 1.15 down)");
  cmd->add_flag("--vary-light", opt->vary_light,
                "A light drawn from the seed: the sun 5-60 degrees up (a low sun warmer and dimmer), one clip in four "
                "overcast; geometry and labels unchanged");
  cmd->footer(
      "Writes OUT/clip.mp4 (H.264) and OUT/gt.npz (ground truth in the prediction format: depth, local and world\n"
      "points, camera_poses, intrinsics, segmentation, motion, conf, instance, images). Sky pixels have depth 1000 m\n"
      "and conf 0; motion is 1 on things that move in the world (parked cars are 0).");
  cmd->callback([opt] {
    const Size size = parse_size(opt->size, "--frame-size");  // validated while parsing
    SynthOptions options;
    options.seed = opt->seed;
    options.frames = opt->frames;
    options.hz = opt->hz;
    options.width = size.width;
    options.height = size.height;
    options.vary_camera = opt->vary_camera;
    options.vary_light = opt->vary_light;
    ensure_writable_dir(opt->out);  // fail before rendering, not after
    const auto start = std::chrono::steady_clock::now();
    const SynthClip clip = render_synthetic_clip(options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const SynthOutputPaths paths = write_synthetic_clip(clip, options.hz, opt->out, opt->png);
    std::cout << "rendered " << options.frames << " frames at " << size.width << "x" << size.height << " in " << seconds
              << " s (seed " << options.seed << ", " << clip.objects.size() << " objects)\n"
              << "wrote " << paths.video.string() << "\n"
              << "wrote " << paths.ground_truth.string() << "\n";
    if (!paths.frames.empty()) std::cout << "wrote " << paths.frames.string() << "/\n";
  });
}

}  // namespace lfg::app
