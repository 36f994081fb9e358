#include "app/bench.h"
#include "app/commands.h"

namespace lfg::app {

void add_bench_fuse(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("fuse", "Benchmark fuse");
  cmd->callback([] { not_built("bench fuse"); });
}

}  // namespace lfg::app
