#pragma once
// The end of a batch: a table of every clip (status, time, frames, windows, ATE, size) and the same as
// JSON (docs/batches.md).
#include <nlohmann/json.hpp>
#include <string>

#include "recon/batch/batch_run.h"

namespace lfg::batch {

nlohmann::json summary_json(const BatchResult& result);
std::string summary_table(const BatchResult& result);

}  // namespace lfg::batch
