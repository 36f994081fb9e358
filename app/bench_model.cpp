#include "app/bench.h"
#include "app/commands.h"

namespace lfg::app {

void add_bench_model(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("model", "Benchmark model");
  cmd->callback([] { not_built("bench model"); });
}

}  // namespace lfg::app
