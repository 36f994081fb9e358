#pragma once
// fusion_report.json: the record of how a run's fusion went, written beside the scene (motion source,
// pixel counts per filter, per-window chaining, pose refinement, predicted-versus-observed object
// poses, warnings, seconds). Its keys are listed in docs (the output folder).
#include <nlohmann/json.hpp>

#include "pipeline/pipeline.h"

namespace lfg::pipeline {

// FUSION_SECONDS: the fusion alone, without writing.
nlohmann::json fusion_report_json(const Result& result, double fusion_seconds);

}  // namespace lfg::pipeline
