#include "app/bench.h"
#include "app/commands.h"

namespace lfg::app {

void add_bench_synth(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("synth", "Benchmark synth");
  cmd->callback([] { not_built("bench synth"); });
}

}  // namespace lfg::app
