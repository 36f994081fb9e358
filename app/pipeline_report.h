#pragma once
// What `lfg4d fuse`, `run` and `batch` print after a pipeline run: the fusion summary (frames, windows
// and their chaining, refinement, pixels, clouds, moving objects) and each export with its size.
#include <cstdio>
#include <filesystem>

#include "pipeline/pipeline.h"

namespace lfg::app {

void print_fusion(const pipeline::Result& result, const pipeline::Options& options, std::FILE* log);
void print_exports(const pipeline::Result& result, std::FILE* log);

}  // namespace lfg::app
