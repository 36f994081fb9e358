#include "pipeline/clip_parts.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/file_read.h"
#include "recon/fusion/move_scene.h"
#include "recon/fusion/scene_io.h"
#include "recon/json_integer.h"
#include "recon/scene_at_time.h"
#include "splat/tum_export.h"

namespace lfg::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

int PartsIndex::part_at(double t) const {
  int at = 0;
  for (size_t k = 1; k < parts.size(); ++k)
    if (parts[k].start() <= t + kTimeEpsilon) at = static_cast<int>(k);
  return at;
}

bool is_parts_folder(const fs::path& dir) { return fs::is_directory(dir) && fs::exists(dir / kPartsIndexFile); }

void save_parts_index(const PartsIndex& index, const fs::path& dir) {
  json parts = json::array();
  for (const ClipPart& p : index.parts)
    parts.push_back({{"dir", p.dir}, {"first_tick", p.first_tick}, {"ticks", p.ticks}, {"times", p.times},
                     {"frame_index", p.frame_index}});
  const json j = {{"format", "lfg4d-parts"},
                  {"version", 1},
                  {"source", index.source},
                  {"part_frames", index.part_frames},
                  {"shared_frames", index.shared_frames},
                  {"metres_per_unit", index.metres_per_unit},
                  {"fingerprint", index.fingerprint},
                  {"parts", parts}};
  write_file_atomic(dir / kPartsIndexFile, j.dump() + "\n");
}

PartsIndex load_parts_index(const fs::path& dir) {
  const fs::path file = dir / kPartsIndexFile;
  const json j = json::parse(read_text_file(file), nullptr, false);
  auto bad = [&](const std::string& what) { return file_error(file.string(), what); };
  if (!j.is_object() || j.value("format", "") != "lfg4d-parts") throw bad("not an lfg4d parts index");
  if (!j.contains("parts") || !j["parts"].is_array() || j["parts"].empty()) throw bad("lists no parts");
  PartsIndex index;
  index.source = j.value("source", "");
  if (!json_integer_in(j.value("part_frames", json()), 1, 1 << 24) ||
      !json_integer_in(j.value("shared_frames", json()), 0, 1 << 24))
    throw bad("part_frames and shared_frames must be positive integers");
  index.part_frames = j["part_frames"].get<int>();
  index.shared_frames = j["shared_frames"].get<int>();
  if (j.contains("metres_per_unit") && j["metres_per_unit"].is_number()) index.metres_per_unit = j["metres_per_unit"];
  if (j.contains("fingerprint") && j["fingerprint"].is_string()) index.fingerprint = j["fingerprint"];
  for (const json& p : j["parts"]) {
    const std::string where = "part " + std::to_string(index.parts.size());
    if (!p.is_object() || !p.contains("dir") || !p["dir"].is_string()) throw bad(where + " names no folder");
    ClipPart part;
    part.dir = p["dir"].get<std::string>();
    // A part is a folder beside the index, never a path elsewhere.
    if (part.dir.empty() || fs::path(part.dir).filename() != fs::path(part.dir) || part.dir == "." || part.dir == "..")
      throw bad(where + ": '" + part.dir + "' is not a folder name");
    if (!json_integer_in(p.value("first_tick", json()), 0, 1 << 30) || !json_integer_in(p.value("ticks", json()), 1, 1 << 24))
      throw bad(where + ": first_tick and ticks must be non-negative integers");
    part.first_tick = p["first_tick"].get<int>();
    part.ticks = p["ticks"].get<int>();
    const json& times = p.value("times", json());
    const json& frames = p.value("frame_index", json());
    if (!times.is_array() || !frames.is_array() || times.size() != static_cast<size_t>(part.ticks) ||
        frames.size() != times.size())
      throw bad(where + ": times and frame_index must list its " + std::to_string(part.ticks) + " frames");
    for (size_t k = 0; k < times.size(); ++k) {
      if (!times[k].is_number() || !json_integer_in(frames[k], 0, 1 << 30)) throw bad(where + ": a frame is not a number");
      part.times.push_back(times[k].get<double>());
      part.frame_index.push_back(frames[k].get<int>());
      if (k > 0 && !(part.times[k] > part.times[k - 1])) throw bad(where + ": its times do not increase");
    }
    if (!index.parts.empty() && !(part.start() >= index.parts.back().start())) throw bad(where + " starts before the part before it");
    index.parts.push_back(std::move(part));
  }
  return index;
}

std::vector<metrics::TrajectoryFrame> parts_trajectory(const fs::path& dir) {
  const PartsIndex index = load_parts_index(dir);
  std::vector<std::pair<double, int>> frames;  // (time, frame) of every part's frames, by time
  for (const ClipPart& p : index.parts)
    for (size_t i = 0; i < p.times.size(); ++i) frames.emplace_back(p.times[i], p.frame_index[i]);
  std::sort(frames.begin(), frames.end());
  const fs::path file = dir / "trajectory_observed.txt";
  std::vector<metrics::TrajectoryFrame> out;
  for (const metrics::TimedPose& pose : metrics::read_tum_trajectory(file)) {
    // The file's times are printed to microseconds at least; the frames are a frame period apart.
    auto it = std::lower_bound(frames.begin(), frames.end(), std::make_pair(pose.time - 1e-4, -1));
    if (it == frames.end() || std::abs(it->first - pose.time) > 1e-4)
      throw file_error(file.string(), "no part holds a frame at " + std::to_string(pose.time) + " s");
    out.push_back({it->second, pose.time, pose.cam_to_world});
  }
  return out;
}

namespace {

// The clip's first N frames (and their ticks, source indices, times).
void keep_first(Clip& clip, size_t n) {
  clip.frames.resize(n);
  clip.frame_index.resize(n);
  clip.tick.resize(n);
  clip.time.resize(n);
}

// The whole clip's trajectory, a camera per frame without images: observed and predicted cameras of
// each part from its first frame on replace the earlier part's (the later part shows those frames).
class ClipTrajectory {
 public:
  void add_part(const Scene4D& part, int first_frame) {
    // A predicted camera belongs with the observed frame its window predicted it from.
    auto owner = [](const SceneCamera& c) { return c.is_future ? c.predicted_from : c.frame_index; };
    auto& cams = cameras_.cameras;
    cams.erase(std::remove_if(cams.begin(), cams.end(), [&](const SceneCamera& c) { return owner(c) >= first_frame; }),
               cams.end());
    for (const SceneCamera& c : part.cameras) {
      SceneCamera light = c;
      light.image.release();
      cameras_.cameras.push_back(std::move(light));
    }
  }
  void write(const fs::path& dir) const {
    splat::write_tum_trajectory(dir / "trajectory_observed.txt", cameras_, false);
    splat::write_tum_trajectory(dir / "trajectory_predicted.txt", cameras_, true);
  }

 private:
  Scene4D cameras_;
};

const SceneCamera* observed_camera(const Scene4D& scene, int frame_index) {
  for (const SceneCamera& c : scene.cameras)
    if (!c.is_future && c.frame_index == frame_index) return &c;
  return nullptr;
}

std::string part_name(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "part-%03d", k);
  return name;
}

// The parts a run with FINGERPRINT wrote into OUT before (a run killed, or rerun), up to the first
// whose folder is not whole; none when OUT holds another run's parts or none.
std::vector<ClipPart> parts_written(const fs::path& out, const std::string& fingerprint, int size, int shared) {
  if (fingerprint.empty() || !is_parts_folder(out)) return {};
  PartsIndex before;
  try {
    before = load_parts_index(out);
  } catch (const Error& e) {
    spdlog::warn("{}: not resumed: {}", out.string(), e.what());
    return {};
  }
  if (before.fingerprint != fingerprint || before.part_frames != size || before.shared_frames != shared) return {};
  std::vector<ClipPart> kept;
  for (ClipPart& p : before.parts) {
    if (!fs::exists(out / p.dir / "scene.json") || !fs::exists(out / p.dir / "scene.npz")) break;
    kept.push_back(std::move(p));
  }
  return kept;
}

void add_stats(PredictStats& sum, const PredictStats& s) {
  sum.windows += s.windows;
  sum.computed += s.computed;
  sum.reused += s.reused;
  sum.seconds += s.seconds;
}

}  // namespace

ClipRun run_clip_in_parts(const fs::path& path, const Options& options, const PartsOptions& parts, const Models& models,
                          const Callbacks& callbacks, const std::function<void(int, const Result&)>& on_part) {
  const fs::path out = options.scene_dir;
  const int limit = options.decode.max_frames;  // the user's, counted from the clip's start
  const int size = parts.frames;
  const int shared = std::max(1, options.predict.observed);
  if (size > 0 && size <= shared)
    throw Error("a part must hold more frames than the " + std::to_string(shared) + " it shares with the one before");
  ClipRun run;

  // Each part's frames, and the allowance beyond them: a clip that fits in one part with it runs as one
  // scene, as it always has, and the last part takes a tail that would be shorter.
  const int longest = size + size / 4;
  auto frames_from = [&](ClipOptions decode, int first_tick) {
    decode.first_tick = first_tick;
    decode.max_frames = limit > 0 ? std::min(longest + 1, limit - first_tick) : longest + 1;
    return load_clip(path, decode);
  };
  Clip clip = size > 0 ? frames_from(options.decode, 0) : load_clip(path, options.decode);
  if (size == 0 || static_cast<int>(clip.size()) <= longest) {
    if (!out.empty()) fs::remove(out / kPartsIndexFile);  // a parts run's index before would shadow this scene
    run.frames = static_cast<int>(clip.size());
    const Result r = pipeline::run(Input::decoded(std::move(clip)), options, models, callbacks);
    run.predict = r.predict_stats;
    if (on_part) on_part(-1, r);
    return run;
  }
  if (out.empty()) throw Error(path.string() + ": a clip in parts needs an output folder");
  fs::remove(out / "scene.json");  // a one-scene run's scene before would shadow the parts
  run.in_parts = true;
  run.index.source = path.string();
  run.index.part_frames = size;
  run.index.shared_frames = shared;
  run.index.fingerprint = parts.fingerprint;
  ClipTrajectory trajectory;
  Eigen::Matrix4f joint = Eigen::Matrix4f::Identity();  // this part's first camera, in the clip's world
  // The parts a run of the same clip, weights and options wrote before stay; the clip goes on after them.
  int k0 = 0;
  for (ClipPart& p : parts_written(out, parts.fingerprint, size, shared)) {
    const Scene4D scene = fusion::load_scene(out / p.dir);
    trajectory.add_part(scene, p.frame_index.front());
    const SceneCamera* next = observed_camera(scene, p.frame_index[p.ticks - shared]);
    if (!next) break;
    joint = next->cam_to_world;
    if (k0 == 0) run.index.metres_per_unit = scene.metres_per_unit;
    run.frames += p.ticks - (k0 == 0 ? 0 : shared);
    spdlog::info("{}: part {} ({}) was written by a run of the same clip, weights and options: kept", path.string(), k0, p.dir);
    run.index.parts.push_back(std::move(p));
    ++k0;
  }
  if (k0 > 0) {
    const ClipPart& p = run.index.parts.back();
    clip = frames_from(options.decode, p.first_tick + p.ticks - shared);
    if (static_cast<int>(clip.size()) <= shared) {  // the clip ended with that part: the run was whole
      save_parts_index(run.index, out);
      trajectory.write(out);
      return run;
    }
  }
  for (int k = k0;; ++k) {
    const bool last = static_cast<int>(clip.size()) <= longest;
    if (!last) keep_first(clip, size);
    const int first_tick = clip.tick.front(), first_frame = clip.frame_index.front();
    const int ticks = static_cast<int>(clip.size());
    ClipPart part{part_name(k), first_tick, ticks, clip.time, clip.frame_index};
    spdlog::info("{}: part {} (frames {} to {}, {:.1f} to {:.1f} s)", path.string(), k, clip.frame_index.front(),
                 clip.frame_index.back(), clip.time.front(), clip.time.back());
    Options o = options;
    o.scene_dir = out / part.dir;
    if (!options.prediction_file.empty()) o.prediction_file = o.scene_dir / options.prediction_file.filename();
    if (!options.predict.cache_dir.empty()) o.predict.cache_dir = o.scene_dir / options.predict.cache_dir.filename();
    fs::create_directories(o.scene_dir);
    Callbacks cb = callbacks;
    cb.on_fused = [&](Scene4D& scene) {
      if (k == 0) return;
      const SceneCamera* first = observed_camera(scene, first_frame);
      if (!first)
        throw file_error(o.scene_dir.string(), "frame " + std::to_string(first_frame) + " has no camera to join it to the part before");
      fusion::move_scene(scene, joint * first->cam_to_world.inverse());
    };
    run.frames += ticks - (k == 0 ? 0 : shared);
    const int next_tick = first_tick + ticks - shared;
    {  // the part's result is released before the next part is decoded
      const Result r = pipeline::run(Input::decoded(std::move(clip)), o, models, cb);
      add_stats(run.predict, r.predict_stats);
      if (k == 0) run.index.metres_per_unit = r.scene.metres_per_unit;
      trajectory.add_part(r.scene, first_frame);
      if (!last) {
        const int next_frame = part.frame_index[ticks - shared];
        const SceneCamera* next = observed_camera(r.scene, next_frame);
        if (!next)
          throw file_error(o.scene_dir.string(), "frame " + std::to_string(next_frame) + " has no camera to join the next part to");
        joint = next->cam_to_world;
      }
      if (on_part) on_part(k, r);
    }
    run.index.parts.push_back(std::move(part));
    save_parts_index(run.index, out);  // after each part: what is written is always a whole clip so far
    trajectory.write(out);
    if (last) break;
    // The next part starts with this part's last `shared` frames.
    clip = frames_from(options.decode, next_tick);
  }
  return run;
}

}  // namespace lfg::pipeline
