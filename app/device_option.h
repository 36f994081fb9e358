#pragma once
// `--device cpu|cuda|auto`, declared once here for every command that runs the network (predict, run,
// view, bench model, train, validate). The value is resolved by lfg::resolve_device
// (recon/model/device.h) when the command runs, so a CUDA request on a CPU build fails in one line.
#include <CLI/CLI.hpp>
#include <string>

namespace lfg::app {

void add_device_option(CLI::App& cmd, std::string& device);

}  // namespace lfg::app
