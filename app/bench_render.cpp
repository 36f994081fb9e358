#include "app/bench.h"
#include "app/commands.h"

namespace lfg::app {

void add_bench_render(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("render", "Benchmark render");
  cmd->callback([] { not_built("bench render"); });
}

}  // namespace lfg::app
