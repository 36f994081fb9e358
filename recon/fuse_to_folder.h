#pragma once
// The step every command that fuses shares (`lfg4d fuse`, `run`, `batch`): a prediction's poses are
// refined once (recon/pose/pose_refine.h), its windows fused (recon/fusion/fuse.h), and the scene
// folder written: OUT/scene.json + scene.npz and OUT/fusion_report.json, the record of how fusion
// went (motion source, pixel counts per filter, per-window chaining, pose refinement, predicted-vs-
// observed object poses, warnings, seconds). Nothing is written when fusion fails. Splat exports
// come after, from splat/ (splat/export_all.h).
#include <filesystem>
#include <nlohmann/json.hpp>

#include "recon/fusion/fuse.h"
#include "recon/fusion/prediction_error.h"
#include "recon/pose/pose_refine.h"
#include "recon/prediction.h"
#include "recon/scene.h"

namespace lfg {

struct FusedFolder {
  Scene4D scene;
  fusion::FuseReport report;
  nlohmann::json refinement;  // pose::refine_poses_once's record (null when the prediction had one)
  fusion::PredictionErrorReport prediction_error;
  double seconds = 0;         // fusion alone
};

FusedFolder fuse_to_folder(Prediction& prediction, const fusion::FuseOptions& fuse, const pose::RefineOptions& refine,
                           const std::filesystem::path& out);

// fusion_report.json's content (also what a caller may print).
nlohmann::json fusion_report_json(const FusedFolder& fused);

}  // namespace lfg
