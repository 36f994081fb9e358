#include "app/fuse_pipeline.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <nlohmann/json.hpp>

#include "app/number_checks.h"
#include "recon/disk_usage.h"
#include "recon/fuse_to_folder.h"
#include "splat/export_all.h"
#include "splat/init_from_scene.h"

namespace lfg::app {

void add_pose_refine_options(CLI::App& cmd, PoseRefineFlags& flags) {
  cmd.add_option("--pose-refine", flags.mode,
                 "Re-solve each window's cameras from point tracks and the model's depth: auto (where it lowers the "
                 "reprojection error), on, off")
      ->capture_default_str()->check(CLI::IsMember({"auto", "on", "off"}));
  cmd.add_option("--depth-prior", flags.depth_prior,
                 "How far refinement trusts the model's depth: the Cauchy scale of its log-depth prior (larger = looser; "
                 "2-4 suits a small model on real video, see README)")
      ->capture_default_str()->check(positive_number());
  cmd.add_option("--depth-tilt", flags.depth_tilt,
                 "How far refinement lets each frame's model depth ramp across the image: the scale of a prior on its "
                 "log-depth gradient (0 = no ramp; see README)")
      ->capture_default_str()->check(non_negative_number());
  cmd.add_option("--heading-prior", flags.heading_prior,
                 "How far refinement lets a camera travel off its heading, sideways, in degrees (a car cannot slide; "
                 "0 = no prior; see README)")
      ->capture_default_str()->check(number_in(0.0, 90.0));
}

pose::RefineOptions PoseRefineFlags::options() const {
  pose::RefineOptions o;
  o.mode = pose::parse_refine_mode(mode);
  o.solver.depth_prior_sigma = depth_prior;
  o.solver.depth_tilt_sigma = depth_tilt;
  o.solver.heading_sigma_deg = heading_prior;
  return o;
}

void add_untrained_size_flag(CLI::App& cmd, bool& allow) {
  cmd.add_flag("--untrained-size", allow,
               "Run a checkpoint trained at one input size at another --size anyway (its output is not to be trusted)");
}

void add_fusion_options(CLI::App& cmd, FuseCommandOptions& o) {
  add_pose_refine_options(cmd, o.pose_refine);
  const char* group = "Fusion";
  cmd.add_option("--voxel", o.voxel, "Voxel size in world units (0 = --voxel-fraction x median depth)")
      ->check(non_negative_number())->group(group);
  cmd.add_option("--voxel-fraction", o.voxel_fraction, "Voxel size as a fraction of the median depth")
      ->capture_default_str()->check(positive_number())->group(group);
  cmd.add_option("--min-conf", o.min_confidence, "Drop pixels with confidence below this probability")
      ->capture_default_str()->check(number_in(0.0, 1.0))->group(group);
  cmd.add_option("--conf-percentile", o.confidence_percentile, "Also drop this lowest percentage of each frame's confidences")
      ->capture_default_str()->check(number_in(0.0, 100.0))->group(group);
  cmd.add_flag("--keep-sky", o.keep_sky, "Keep pixels labelled sky")->group(group);
  cmd.add_option("--depth-edge", o.depth_edge, "Flying-pixel filter: relative depth second difference (0 = off)")
      ->capture_default_str()->check(non_negative_number())->group(group);
  cmd.add_option("--normal-edge", o.normal_edge, "Drop pixels whose normal turns by more than this many degrees (0 = off)")
      ->capture_default_str()->check(number_in(0.0, 180.0))->group(group);
  cmd.add_option("--motion", o.motion, "Moving pixels from: auto (head if present, else geometry), head, geometry, none")
      ->capture_default_str()->check(CLI::IsMember({"auto", "head", "geometry", "none"}))->group(group);
  cmd.add_option("--max-motion", o.max_motion, "Motion probability above which a pixel is moving")
      ->capture_default_str()->check(number_in(0.0, 1.0))->group(group);
  cmd.add_option("--chain-scale", o.chain_scale,
                 "Each window's scale from: ground (the camera's height above the road, as in the first window; "
                 "no drift), overlap (the fit on the shared frame; drifts with the model's depth)")
      ->capture_default_str()->check(CLI::IsMember({"ground", "overlap"}))->group(group);
  cmd.add_flag("--allow-gaps", o.allow_gaps, "A window without overlap starts a new segment instead of failing")->group(group);
  cmd.add_flag("--no-future", o.no_future, "Do not fuse the predicted (future) frames")->group(group);
  cmd.add_option("--hold-out", o.hold_out,
                 "Keep every K-th observed frame out of the clouds (its camera and image stay), so `lfg4d eval --scene DIR "
                 "--photometric` scores the scene on frames it was not built from (0 = none)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& text) {
            int k = -1;
            size_t used = 0;
            try {
              k = std::stoi(text, &used);
            } catch (const std::exception&) {
            }
            return used == text.size() && (k == 0 || k >= 2) ? std::string()
                                                             : std::string("expected 0 (none) or a whole number of at least 2");
          },
          "0 or K>=2"))
      ->group(group);
}

void add_fuse_options(CLI::App& cmd, FuseCommandOptions& o) {
  add_fusion_options(cmd, o);
  const char* group = "Exports";
  cmd.add_flag("--no-export", o.no_export, "Write only the scene folder (no splats, PLY, GLB, TUM, COLMAP)")->group(group);
  cmd.add_flag("--full-sequence", o.full_sequence,
               "Write every static splat into each splats_sequence frame too (self-contained frames, about the size "
               "of splats_static.ply each; the size is printed first)")
      ->group(group);
  cmd.add_option("--sh-degree", o.sh_degree, "SH degree of the 3DGS PLY (3 = exact INRIA layout, 0 = DC only)")
      ->capture_default_str()->check(CLI::IsMember({0, 3}))->group(group);
}

fusion::FuseOptions to_fuse_options(const FuseCommandOptions& c) {
  fusion::FuseOptions o;
  o.voxel_size = c.voxel;
  o.voxel_fraction = c.voxel_fraction;
  o.filter.min_confidence = c.min_confidence;
  o.filter.confidence_percentile = c.confidence_percentile;
  o.filter.remove_sky = !c.keep_sky;
  o.filter.depth_edge_rtol = c.depth_edge;
  o.filter.normal_edge_degrees = c.normal_edge;
  o.chain.max_motion = c.max_motion;
  o.chain.allow_gaps = c.allow_gaps;
  o.chain.scale = fusion::parse_chain_scale(c.chain_scale);
  o.fuse_future = !c.no_future;
  o.hold_out_every = c.hold_out;
  o.motion = c.motion == "head" ? fusion::MotionSource::Head
             : c.motion == "geometry" ? fusion::MotionSource::Geometry
             : c.motion == "none" ? fusion::MotionSource::None
                                  : fusion::MotionSource::Auto;
  return o;
}

void fuse_and_write(Prediction& prediction, const FuseCommandOptions& options, const std::filesystem::path& out,
                    std::FILE* log) {
  const FusedFolder fused = fuse_to_folder(prediction, to_fuse_options(options), options.pose_refine.options(), out);
  const Scene4D& scene = fused.scene;
  const fusion::FuseReport& report = fused.report;
  const nlohmann::json& refinement = fused.refinement;
  const fusion::PredictionErrorReport& prediction_error = fused.prediction_error;
  const double fuse_seconds = fused.seconds;

  std::fprintf(log, "fused %d observed + %d predicted frames from %zu windows in %.2f s (moving pixels from the %s)\n",
              report.observed_frames, report.future_frames, scene.windows.size(), fuse_seconds, report.motion_source.c_str());
  for (const auto& w : scene.windows)
    if (w.window > 0)
      std::fprintf(log, "  window %d: scale %.4f, residual %s, %d correspondences%s\n", w.window, w.scale,
                  std::isfinite(w.residual) ? std::to_string(w.residual).c_str() : "n/a (gap)", w.correspondences,
                  w.segment > 0 ? (", segment " + std::to_string(w.segment)).c_str() : "");
  if (refinement.is_object())
    std::fprintf(log, "  pose refinement (%s): %d of %zu windows refined\n", refinement["mode"].get<std::string>().c_str(),
                refinement["applied"].get<int>(), refinement["windows"].size());
  if (report.held_out_frames > 0)
    std::fprintf(log, "  held out of the clouds: %d observed frames (every %d-th)\n", report.held_out_frames,
                 options.hold_out);
  std::fprintf(log, "  observed pixels: %s\n", report.observed.summary().c_str());
  std::fprintf(log, "  static cloud %zu points (voxel %.4g), predicted cloud %zu points, %zu moving objects, %zu dynamic frames\n",
              scene.static_cloud.size(), scene.voxel_size, scene.predicted_cloud.size(), scene.instances.size(),
              scene.dynamic_frames.size());
  if (prediction_error.all.pairs > 0)
    std::fprintf(log, "  predicted object poses vs later observed: %d pairs, mean %.3g (max %.3g) world units, %.2f deg\n",
                prediction_error.all.pairs, prediction_error.all.mean_translation, prediction_error.all.max_translation,
                prediction_error.all.mean_rotation_deg);
  std::fprintf(log, "wrote %s (scene.json, scene.npz, fusion_report.json)\n", out.string().c_str());
  if (options.no_export) return;

  const auto splat_start = std::chrono::steady_clock::now();
  const splat::GaussianScene splats = splat::init_from_scene(scene);
  splat::ExportOptions export_options;
  export_options.sh_degree = options.sh_degree;
  export_options.sequence_with_static = options.full_sequence;
  if (options.full_sequence)
    std::fprintf(log, "writing a full-frame splat sequence (static + moving splats in every frame): %s\n",
                 byte_text(splat::sequence_bytes(scene, splats, export_options)).c_str());
  const auto files = splat::export_all(scene, splats, out, export_options);
  const double export_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - splat_start).count();
  std::fprintf(log, "splats and exports in %.2f s:\n", export_seconds);
  for (const auto& f : files)
    std::fprintf(log, "  %-24s %9s  %s\n", f.path.filename().string().c_str(), byte_text(disk_bytes(f.path)).c_str(),
                 f.description.c_str());
}

}  // namespace lfg::app
