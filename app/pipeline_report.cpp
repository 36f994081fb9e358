#include "app/pipeline_report.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "recon/disk_usage.h"

namespace lfg::app {

void print_fusion(const pipeline::Result& r, const pipeline::Options& options, std::FILE* log) {
  const Scene4D& scene = r.scene;
  const fusion::FuseReport& report = r.fuse_report;
  std::fprintf(log, "fused %d observed + %d predicted frames from %zu windows in %.2f s (motion: %s)\n",
               report.observed_frames, report.future_frames, scene.windows.size(), r.seconds.fuse,
               report.motion_source.c_str());
  for (const auto& w : scene.windows)
    if (w.window > 0)
      std::fprintf(log, "  window %d: scale %.4f, residual %s, %d correspondences%s\n", w.window, w.scale,
                   std::isfinite(w.residual) ? std::to_string(w.residual).c_str() : "n/a (gap)", w.correspondences,
                   w.segment > 0 ? (", segment " + std::to_string(w.segment)).c_str() : "");
  if (r.refinement.is_object())
    std::fprintf(log, "  pose refinement (%s): %d of %zu windows refined\n", r.refinement["mode"].get<std::string>().c_str(),
                 r.refinement["applied"].get<int>(), r.refinement["windows"].size());
  if (report.held_out_frames > 0)
    std::fprintf(log, "  held out of the clouds: %d observed frames (every %d-th)\n", report.held_out_frames,
                 options.fuse.hold_out_every);
  std::fprintf(log, "  units: %s\n", scene.metric() ? ("metres (" + scene.scale_from + ")").c_str() : "the model's own (no road plane found)");
  std::fprintf(log, "  observed pixels: %s\n", report.observed.summary().c_str());
  std::fprintf(log, "  static cloud %zu points (voxel %.4g), predicted cloud %zu points, %zu moving objects, %zu dynamic frames\n",
               scene.static_cloud.size(), scene.voxel_size, scene.predicted_cloud.size(), scene.instances.size(),
               scene.dynamic_frames.size());
  int moving_tracks = 0;
  for (const auto& t : report.motion_tracks) moving_tracks += t.moving;
  if (!report.motion_tracks.empty())
    std::fprintf(log, "  geometric motion: %d of %zu vehicle and person tracks moving\n", moving_tracks, report.motion_tracks.size());
  if (report.moving_vehicle_share >= 0)
    std::fprintf(log, "  moving: %.1f %% of the vehicle pixels, %.1f %% of the others\n", 100 * report.moving_vehicle_share,
                 100 * std::max(report.moving_other_share, 0.0));
  const auto& error = r.prediction_error.all;
  if (error.pairs > 0)
    std::fprintf(log, "  predicted object poses vs later observed: %d pairs, mean %.3g (max %.3g) world units, %.2f deg\n",
                 error.pairs, error.mean_translation, error.max_translation, error.mean_rotation_deg);
  std::fprintf(log, "wrote %s (scene.json, scene.npz, fusion_report.json)\n", options.scene_dir.string().c_str());
}

void print_exports(const pipeline::Result& r, std::FILE* log) {
  if (r.exports.empty()) return;
  std::fprintf(log, "splats and exports in %.2f s:\n", r.seconds.splats + r.seconds.exports);
  for (const auto& f : r.exports)
    std::fprintf(log, "  %-24s %9s  %s\n", f.path.filename().string().c_str(), byte_text(disk_bytes(f.path)).c_str(),
                 f.description.c_str());
}

}  // namespace lfg::app
