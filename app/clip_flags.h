#pragma once
// The clip options of the command line, declared once here for every command that reads a clip
// (predict, run, view: the model runs over it; fuse, figure: colours from it).
#include <CLI/CLI.hpp>
#include <string>

#include "recon/clip.h"
#include "recon/network_view.h"
#include "recon/prediction.h"

namespace lfg::app {

struct ClipFlags {
  double hz = 0;   // default of --hz (the command's own: run and view sample at 10 Hz)
  double fps = 0;  // 0: a folder of frames is read at kDefaultFolderFps, with a warning
  int max_frames = 0;
  std::string aspect = "crop";
  std::string intrinsics;  // --intrinsics fx,fy,cx,cy (source pixels); empty: a calib.txt beside frames, else unknown

  ClipOptions clip_options() const;
  AspectMode aspect_mode() const { return parse_aspect_mode(aspect); }
};

// --fps, on every command that reads a clip.
void add_fps_flag(CLI::App& cmd, ClipFlags& flags);
// --hz (default flags.hz), --fps and --max-frames: how a clip is sampled (also `segment`).
void add_sampling_flags(CLI::App& cmd, ClipFlags& flags);
// The sampling flags, --aspect and --intrinsics, on the commands that run the model over a clip.
void add_model_clip_flags(CLI::App& cmd, ClipFlags& flags);
// How to read the clip a prediction came from: at the sampling rate recorded in its options, and at
// its recorded frame rate unless --fps was given.
ClipOptions clip_options_for(const Prediction& prediction, const ClipFlags& flags);

}  // namespace lfg::app
