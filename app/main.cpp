// lfg4d: explore driving videos in 4D with LFG. Subcommands are the product's verbs.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "app/commands.h"
#include "recon/error.h"
#include "recon/library_logs.h"

namespace lfg::app {

Size parse_size(const std::string& text, const std::string& flag) {
  Size s;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &s.width, &x, &s.height, &extra) != 3 || (x != 'x' && x != 'X') ||
      s.width <= 0 || s.height <= 0)
    throw CLI::ValidationError(flag, "'" + text + "' is not WIDTHxHEIGHT (for example 518x294)");
  return s;
}

}  // namespace lfg::app

int main(int argc, char** argv) {
  CLI::App app{"lfg4d: explore driving videos in 4D with LFG (Learning to Drive is a Free Gift)"};
  app.set_version_flag("--version", LFG_VERSION);
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Log debugging detail");
  using namespace lfg::app;
  for (auto add : {add_synth, add_predict, add_fuse, add_run, add_batch, add_render, add_figure, add_view, add_eval, add_validate,
                   add_train, add_teach, add_segment, add_bench, add_doctor})
    add(app);
  // Logs go to stderr: stdout carries what a command prints as its result (tables, `--json`).
  spdlog::set_default_logger(spdlog::stderr_color_mt("lfg4d"));
  app.parse_complete_callback([&] {
    spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
    lfg::configure_library_logs(verbose);
  });
  // A usage error is one line too, in the same shape as a failure's (CLI11 adds a second line).
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("lfg4d: error: ") + e.what() + " (see --help)\n";
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const lfg::UsageError& e) {
    std::cerr << "lfg4d: error: " << e.what() << "\n";
    return 2;
  } catch (const lfg::Error& e) {
    std::cerr << "lfg4d: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "lfg4d: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
