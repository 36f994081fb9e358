#pragma once
// Each subcommand lives in its own app/cmd_*.cpp and registers itself here. Callbacks throw
// lfg::Error for failures (exit 1); CLI11 reports bad usage (exit 2).
#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

namespace lfg::app {

void add_synth(CLI::App& root);
void add_predict(CLI::App& root);
void add_fuse(CLI::App& root);
void add_run(CLI::App& root);
void add_batch(CLI::App& root);
void add_render(CLI::App& root);
void add_figure(CLI::App& root);
void add_view(CLI::App& root);
void add_eval(CLI::App& root);
void add_validate(CLI::App& root);
void add_train(CLI::App& root);
void add_bench(CLI::App& root);
void add_doctor(CLI::App& root);
void add_teach(CLI::App& root);
void add_segment(CLI::App& root);

// Throws lfg::Error when the output path (out_option's value) is one of the inputs (option name,
// path) by any spelling or link: a command must never overwrite what it reads.
void refuse_output_over_input(const std::string& out_option, const std::string& out,
                              const std::vector<std::pair<std::string, std::string>>& inputs);
// Throws lfg::UsageError naming out_option when OUT, a folder a command fills
// with many outputs, is one of the inputs (description, path), lies inside one of them, or holds one,
// with links followed: a clip folder, say, would otherwise be filled or replaced by its own results.
void refuse_output_folder_among_inputs(const std::string& out_option, const std::string& out,
                                       const std::vector<std::pair<std::string, std::string>>& inputs);

// Parses "WxH" (e.g. 518x294), the value of FLAG; throws CLI::ValidationError naming FLAG on anything else.
// Each size has its own flag: --size is the network's input, --frame-size a synthetic clip's frames,
// --image-size a rendered image's, --window-size the viewer's window.
struct Size {
  int width = 0, height = 0;
};
Size parse_size(const std::string& text, const std::string& flag);

}  // namespace lfg::app
