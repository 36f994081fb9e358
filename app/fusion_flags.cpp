#include "app/fusion_flags.h"

#include <stdexcept>
#include <string>

#include "app/number_checks.h"
#include "recon/error.h"
#include "splat/export_all.h"

namespace lfg::app {

void add_pose_refine_options(CLI::App& cmd, PoseRefineFlags& flags) {
  cmd.add_option("--pose-refine", flags.mode,
                 "Re-solve each window's cameras from point tracks and the model's depth: auto (where it lowers the "
                 "reprojection error), on, off")
      ->capture_default_str()->check(CLI::IsMember({"auto", "on", "off"}));
  cmd.add_option("--depth-prior", flags.depth_prior,
                 "How far refinement trusts the model's depth: the Cauchy scale of its log-depth prior (larger = looser; "
                 "2-4 suits a small model on real video, see docs/fusion-and-outputs.md)")
      ->capture_default_str()->check(positive_number());
  cmd.add_option("--depth-tilt", flags.depth_tilt,
                 "How far refinement lets each frame's model depth ramp across the image: the scale of a prior on its "
                 "log-depth gradient (0 = no ramp; see docs/fusion-and-outputs.md)")
      ->capture_default_str()->check(non_negative_number());
  cmd.add_option("--heading-prior", flags.heading_prior,
                 "How far refinement lets a camera travel off its heading, sideways, in degrees (a car cannot slide; "
                 "0 = no prior; see docs/fusion-and-outputs.md)")
      ->capture_default_str()->check(number_in(0.0, 90.0));
  cmd.add_option("--travel", flags.travel,
                 "Each window's camera steps from: poses (the refined cameras), road (the flow of the road pixels on the "
                 "road plane; needs semantics; see docs/fusion-and-outputs.md)")
      ->capture_default_str()->check(CLI::IsMember({"poses", "road"}));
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
  cmd.add_option("--motion", o.motion,
                 "Moving pixels from: model (the motion head, if any), geometric (optical flow against the static world's, on the "
                 "vehicle and person regions), both (their union; either alone where the prediction lacks what the other "
                 "needs), none (see docs/fusion-and-outputs.md)")
      ->capture_default_str()->check(CLI::IsMember({"model", "geometric", "both", "none"}))->group(group);
  cmd.add_option("--max-motion", o.max_motion, "Motion probability above which a pixel is moving")
      ->capture_default_str()->check(number_in(0.0, 1.0))->group(group);
  cmd.add_option("--chain-scale", o.chain_scale,
                 "Each window's scale from: ground (the camera's height above the road, as in the first window; "
                 "no drift), overlap (the fit on the shared frame; drifts with the model's depth)")
      ->capture_default_str()->check(CLI::IsMember({"ground", "overlap"}))->group(group);
  cmd.add_flag("--allow-gaps", o.allow_gaps, "A window without overlap starts a new segment instead of failing")->group(group);
  cmd.add_flag("--no-future", o.no_future, "Do not fuse the predicted (future) frames")->group(group);
  cmd.add_option("--camera-height", o.camera_height,
                 "The camera's height above the road in metres: the scene is scaled to metres by the road plane "
                 "(default: a KITTI calib.txt beside the frames, 1.65; else 1.5, recorded as an assumption)")
      ->check(number_in(0.1, 10.0))
      ->group(group);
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
  std::string names;
  for (const splat::SplatFormat& f : splat::splat_formats()) names += std::string(names.empty() ? "" : ", ") + f.name;
  cmd.add_option("--format", o.formats,
                 "Files of the static splats, a comma-separated list of " + names +
                     " (docs/fusion-and-outputs.md, \"Exported files\")")
      ->capture_default_str()
      ->check([](const std::string& list) {
        splat::ExportOptions scratch;
        try {
          splat::set_splat_formats(scratch, list);
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      })
      ->group(group);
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
  o.motion = fusion::parse_motion_source(c.motion);
  o.camera_height = c.camera_height;
  if (c.camera_height > 0) o.camera_height_from = "--camera-height";
  return o;
}

pipeline::Options to_pipeline_options(const FuseCommandOptions& c, const std::filesystem::path& out) {
  pipeline::Options o;
  o.refine = c.pose_refine.options();
  o.travel = pipeline::parse_travel(c.pose_refine.travel);
  o.fuse = to_fuse_options(c);
  o.exports.sh_degree = c.sh_degree;
  o.exports.sequence_with_static = c.full_sequence;
  splat::set_splat_formats(o.exports, c.formats);
  o.last = c.no_export ? pipeline::Stage::Fuse : pipeline::Stage::Export;
  o.scene_dir = out;
  return o;
}

}  // namespace lfg::app
