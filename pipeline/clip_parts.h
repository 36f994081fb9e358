#pragma once
// A clip too long to hold in memory, run in parts. The whole of a clip (its frames, its prediction,
// its scene and splats) is in memory from decoding to the exports, and grows with the clip: about 6.6
// GB at one minute (docs/performance.md). So a clip longer than PartOptions::frames sampled frames runs
// as consecutive parts, each one run of the pipeline on its own frames, written as a scene folder of
// its own (OUT/part-000, part-001, ...) and released before the next part is decoded; what stays in
// memory across parts is a camera per frame.
//
// Consecutive parts share one window's observed frames (the next part starts with the last
// `observed` frames of the part before). Each part is fused in its own world and then moved rigidly
// (recon/fusion/move_scene.h) so its first frame's camera lands where the part before put that
// frame: every part lives in the first part's world, in the units each part's own road gave it (the
// camera's height above the road). OUT/parts.json indexes them; the viewer opens OUT and loads the
// part holding the cursor's time (ui/scene_source.h). OUT/trajectory_observed.txt and
// trajectory_predicted.txt are the whole clip's TUM trajectories.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pipeline/pipeline.h"
#include "recon/metrics/trajectory_io.h"

namespace lfg::pipeline {

// 50 s at 10 Hz. `run` peaked at 7.0 GB on one scene of 616 frames (the highway looped to a minute) and
// at 6.9 GB on parts of 600 (a last part of 662): a part of 500, and a last part of up to 625, stays
// well under the 8 GB a long clip has to stay within (docs/performance.md).
inline constexpr int kDefaultPartFrames = 500;

struct ClipPart {
  std::string dir;                 // its scene folder, relative to the parts folder
  int first_tick = 0, ticks = 0;   // its sampled frames: clip ticks first_tick .. first_tick + ticks - 1
  std::vector<double> times;       // of those frames, increasing
  std::vector<int> frame_index;    // their source frames
  double start() const { return times.empty() ? 0 : times.front(); }
};

struct PartsIndex {
  std::string source;              // the clip
  int part_frames = 0;             // sampled frames per part
  int shared_frames = 0;           // frames each part shares with the one before
  double metres_per_unit = 0;      // the first part's (each part's scene.json states its own)
  std::string fingerprint;         // PartsOptions::fingerprint of the run that wrote it
  std::vector<ClipPart> parts;
  // The part the viewer shows at time T: the last one starting at or before it (the first before them all).
  int part_at(double t) const;
};

// OUT/parts.json, written atomically. A scene folder holds scene.json; a parts folder holds this.
inline constexpr const char* kPartsIndexFile = "parts.json";
void save_parts_index(const PartsIndex& index, const std::filesystem::path& dir);
// Throws lfg::Error naming the file when it is missing or malformed, or names a part folder outside DIR.
PartsIndex load_parts_index(const std::filesystem::path& dir);
bool is_parts_folder(const std::filesystem::path& dir);

// The whole clip's camera path of the parts folder DIR (its trajectory_observed.txt), each pose with the
// frame parts.json gives its time: what `lfg4d eval --scene DIR` scores. Throws lfg::Error naming the
// file at fault, or a time no part holds.
std::vector<metrics::TrajectoryFrame> parts_trajectory(const std::filesystem::path& dir);

struct PartsOptions {
  // Sampled frames per part; 0: the whole clip is one scene. The last part may run a quarter longer
  // rather than leave a shorter tail: each part takes its metric scale from the median of its own
  // windows' road heights, and a few windows make a poor median (the highway in parts of 80 frames left
  // a 13-frame tail whose last step came out 4 times the others).
  int frames = kDefaultPartFrames;
  // What the run is made from (the clip, the weights, the options; `run` takes batch's fingerprint,
  // recon/batch/fingerprint.h). A rerun into a folder whose parts.json records the same one keeps the
  // parts written there and goes on from the next. Empty: every part is run again.
  std::string fingerprint;
};

struct ClipRun {
  bool in_parts = false;           // false: one scene folder, options.scene_dir itself
  PartsIndex index;                // in_parts: what OUT/parts.json says
  int frames = 0;                  // sampled frames of the clip (shared ones once)
  PredictStats predict;            // summed over the parts
};

// Runs the clip at PATH through every stage into options.scene_dir (prediction_file and
// predict.cache_dir: the names each part's folder uses too): as one scene folder when it has at most
// PARTS.frames sampled frames (and the last part's allowance), else in parts. ON_PART sees each part's result (its number from 0, or
// -1 when the clip is one scene) before it is released. Throws lfg::Error naming the clip or the part at fault, and
// Cancelled.
ClipRun run_clip_in_parts(const std::filesystem::path& path, const Options& options, const PartsOptions& parts,
                          const Models& models, const Callbacks& callbacks = {},
                          const std::function<void(int part, const Result&)>& on_part = {});

}  // namespace lfg::pipeline
