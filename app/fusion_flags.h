#pragma once
// The fusion, pose refinement and export options on the command line, declared once for every command
// that fuses (fuse, run, batch, view, eval), and what they become in the pipeline's options
// (pipeline/pipeline.h).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>

#include "pipeline/pipeline.h"
#include "recon/fusion/fuse.h"
#include "recon/pose/pose_refine.h"
#include "recon/prediction.h"
#include "splat/export_all.h"

namespace lfg::app {

// `--pose-refine`, `--depth-prior`, `--depth-tilt`, `--heading-prior` and `--travel`
// (recon/pose/pose_refine.h), declared once for predict, fuse, run, view and eval.
struct PoseRefineFlags {
  std::string mode = "auto";
  double depth_prior = pose::SolverOptions{}.depth_prior_sigma;
  double depth_tilt = pose::SolverOptions{}.depth_tilt_sigma;
  double heading_prior = pose::SolverOptions{}.heading_sigma_deg;
  std::string travel = pipeline::travel_name(pipeline::Options{}.travel);
  pose::RefineOptions options() const;
};

// Defaults are the libraries' own (fusion::FuseOptions), so each is declared once.
struct FuseCommandOptions {
  float voxel = 0, voxel_fraction = fusion::FuseOptions{}.voxel_fraction;
  float min_confidence = fusion::FilterOptions{}.min_confidence;
  float confidence_percentile = fusion::FilterOptions{}.confidence_percentile;
  float depth_edge = fusion::FilterOptions{}.depth_edge_rtol, normal_edge = fusion::FilterOptions{}.normal_edge_degrees;
  float max_motion = fusion::ChainOptions{}.max_motion;
  bool keep_sky = false, allow_gaps = false, no_future = false, no_export = false, full_sequence = false;
  std::string motion = fusion::to_string(fusion::FuseOptions{}.motion);
  std::string chain_scale = "ground";
  PoseRefineFlags pose_refine;
  int sh_degree = 3;
  std::string formats = splat::splat_format_list({});  // --format: the static splats' files
  int hold_out = 0;  // FuseOptions::hold_out_every
  double camera_height = 0;  // FuseOptions::camera_height; 0: the clip's calib.txt, else assumed (pipeline.h)
};

void add_pose_refine_options(CLI::App& cmd, PoseRefineFlags& flags);
// `--untrained-size` (PredictOptions::untrained_size), declared once for predict and validate.
void add_untrained_size_flag(CLI::App& cmd, bool& allow);
// The fusion options (with --pose-refine), declared once for fuse, run and view.
void add_fusion_options(CLI::App& cmd, FuseCommandOptions& options);
// The fusion options and what is exported (--no-export, --full-sequence, --sh-degree, --format): fuse and run.
void add_fuse_options(CLI::App& cmd, FuseCommandOptions& options);
fusion::FuseOptions to_fuse_options(const FuseCommandOptions& options);
// Refinement, fusion and exports as the flags say, up to the exports (or the scene folder with
// --no-export), written into OUT.
pipeline::Options to_pipeline_options(const FuseCommandOptions& options, const std::filesystem::path& out);

}  // namespace lfg::app
