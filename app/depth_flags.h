#pragma once
// `--depth model|road`, declared once for every command that runs the model over a clip and fuses or
// writes its prediction (predict, run, batch, view): where the observed frames' depth comes from
// (pipeline::Depth).
#include <CLI/CLI.hpp>
#include <string>

#include "pipeline/pipeline.h"

namespace lfg::app {

struct DepthFlags {
  std::string source = "model";
  pipeline::Depth depth() const { return pipeline::parse_depth(source); }
};

void add_depth_flag(CLI::App& cmd, DepthFlags& flags);

}  // namespace lfg::app
