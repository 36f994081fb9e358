#pragma once
// What `lfg4d fuse` and `lfg4d run` share: the fusion options on the command line and the step
// prediction -> fused scene -> scene folder + splat exports + fusion report.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>

#include "recon/fusion/fuse.h"
#include "recon/pose/pose_refine.h"
#include "recon/prediction.h"

namespace lfg::app {

// `--pose-refine`, `--depth-prior`, `--depth-tilt` and `--heading-prior`
// (recon/pose/pose_refine.h), declared once for predict, fuse, run, view and eval.
struct PoseRefineFlags {
  std::string mode = "auto";
  double depth_prior = pose::SolverOptions{}.depth_prior_sigma;
  double depth_tilt = pose::SolverOptions{}.depth_tilt_sigma;
  double heading_prior = pose::SolverOptions{}.heading_sigma_deg;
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
  std::string motion = "auto";
  std::string chain_scale = "ground";
  PoseRefineFlags pose_refine;
  int sh_degree = 3;
  int hold_out = 0;  // FuseOptions::hold_out_every
};

void add_pose_refine_options(CLI::App& cmd, PoseRefineFlags& flags);
// `--untrained-size` (PredictOptions::untrained_size), declared once for predict and validate.
void add_untrained_size_flag(CLI::App& cmd, bool& allow);
// The fusion options (with --pose-refine), declared once for fuse, run and view.
void add_fusion_options(CLI::App& cmd, FuseCommandOptions& options);
// The fusion options and what is exported (--no-export, --full-sequence, --sh-degree): fuse and run.
void add_fuse_options(CLI::App& cmd, FuseCommandOptions& options);
fusion::FuseOptions to_fuse_options(const FuseCommandOptions& options);

// recon/fuse_to_folder.h (refine once, fuse, scene folder and fusion_report.json), then, unless
// --no-export, the splat exports (splat/export_all.h); prints a summary, with each export's size, to
// `log`. Nothing is written when fusion fails.
void fuse_and_write(Prediction& prediction, const FuseCommandOptions& options, const std::filesystem::path& out,
                    std::FILE* log = stdout);

}  // namespace lfg::app
