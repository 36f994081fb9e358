#pragma once
// `lfg4d bench AREA`: each area's benchmark lives in app/bench_AREA.cpp and prints figures with the
// baseline it measured in the same run.
#include <CLI/CLI.hpp>
#include <filesystem>

namespace lfg::app {

void add_bench_synth(CLI::App& bench);
void add_bench_model(CLI::App& bench);
void add_bench_fuse(CLI::App& bench);
// `bench fuse --pred P.npz` (app/bench_fuse_clip.cpp): a whole clip's fusion through the pipeline.
void bench_fuse_clip(const std::filesystem::path& pred, int repeats);
void add_bench_render(CLI::App& bench);
void add_bench_view(CLI::App& bench);
void add_bench_batch(CLI::App& bench);
void add_bench_memory(CLI::App& bench);

}  // namespace lfg::app
