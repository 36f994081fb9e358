#include "app/bench.h"
#include "app/commands.h"

namespace lfg::app {

void add_bench(CLI::App& root) {
  auto* bench = root.add_subcommand("bench", "Measure speed and memory (figures with a baseline from the same run)");
  bench->require_subcommand(1);
  add_bench_synth(*bench);
  add_bench_model(*bench);
  add_bench_fuse(*bench);
  add_bench_render(*bench);
  add_bench_view(*bench);
  add_bench_batch(*bench);
  add_bench_memory(*bench);
}

}  // namespace lfg::app
