#pragma once
// `lfg4d bench AREA`: each area's benchmark lives in app/bench_AREA.cpp and prints figures with the
// baseline it measured in the same run.
#include <CLI/CLI.hpp>

namespace lfg::app {

void add_bench_synth(CLI::App& bench);
void add_bench_model(CLI::App& bench);
void add_bench_fuse(CLI::App& bench);
void add_bench_render(CLI::App& bench);
void add_bench_view(CLI::App& bench);
void add_bench_batch(CLI::App& bench);

}  // namespace lfg::app
