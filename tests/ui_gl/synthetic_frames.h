#pragma once
// A tiny clip for the viewer's inference tests: small synthetic frames (154x84; the predictor resizes
// them to the bundled model's input) as PNGs in a folder (read at 10 Hz: windows of 3 frames start
// every 2 frames).
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/synth/world.h"

namespace lfg::test {

inline std::filesystem::path synthetic_frames(const std::filesystem::path& dir, int frames) {
  SynthOptions o;
  o.frames = frames;
  o.width = 154;
  o.height = 84;
  o.threads = 1;
  const SynthClip clip = render_synthetic_clip(o);
  const std::filesystem::path out = dir / "frames";
  std::filesystem::create_directories(out);
  for (int i = 0; i < frames; ++i) {
    cv::Mat bgr;
    cv::cvtColor(clip.frames[i], bgr, cv::COLOR_RGB2BGR);
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", i);
    cv::imwrite((out / name).string(), bgr);
  }
  return out;
}

}  // namespace lfg::test
