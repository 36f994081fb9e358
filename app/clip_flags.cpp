#include "app/clip_flags.h"

#include <nlohmann/json.hpp>

#include "app/number_checks.h"
#include "recon/camera_calibration.h"

namespace lfg::app {

ClipOptions ClipFlags::clip_options() const {
  ClipOptions o;
  o.hz = hz;
  o.fps = fps;
  o.max_frames = max_frames;
  if (!intrinsics.empty()) o.intrinsics = parse_intrinsics(intrinsics);
  return o;
}

void add_fps_flag(CLI::App& cmd, ClipFlags& flags) {
  cmd.add_option("--fps", flags.fps,
                 "Frame rate of a folder of frames (default " + std::to_string(static_cast<int>(kDefaultFolderFps)) +
                     ", with a warning); a video's own rate wins")
      ->check(positive_number());
}

void add_sampling_flags(CLI::App& cmd, ClipFlags& flags) {
  cmd.add_option("--hz", flags.hz, "Sampling rate: the source frame nearest each tick k/hz (0 = every frame)")
      ->capture_default_str()
      ->check(non_negative_number());
  add_fps_flag(cmd, flags);
  cmd.add_option("--max-frames", flags.max_frames, "Use at most this many sampled frames (0 = all)")
      ->check(non_negative_number());
}

void add_model_clip_flags(CLI::App& cmd, ClipFlags& flags) {
  add_sampling_flags(cmd, flags);
  cmd.add_option("--aspect", flags.aspect,
                 "Frames of another aspect than a fixed-size network input: centre-crop or pad them to it (never "
                 "squashed; pi3's size rule keeps the frames' aspect)")
      ->capture_default_str()
      ->check(CLI::IsMember({"crop", "pad"}));
  cmd.add_option("--intrinsics", flags.intrinsics,
                 "The camera's fx,fy,cx,cy in source pixels, for pose refinement (default: a calib.txt in or beside a "
                 "folder of frames, else the model's own estimate)");
}

ClipOptions clip_options_for(const Prediction& prediction, const ClipFlags& flags) {
  const auto recorded = nlohmann::json::parse(prediction.options, nullptr, false);
  auto number = [&](const char* key) {
    return recorded.is_object() && recorded.contains(key) && recorded[key].is_number() ? recorded[key].get<double>() : 0.0;
  };
  ClipOptions o;
  o.hz = number("hz");
  o.fps = flags.fps > 0 ? flags.fps : number("fps");
  return o;
}

}  // namespace lfg::app
