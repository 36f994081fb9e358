#include "app/batch_jobs.h"

#include <memory>
#include <set>

#include "recon/batch/fingerprint.h"

namespace lfg::app {

batch::RunnerFactory run_clip_factory(const RunOptions& options, const batch::Fingerprinter& fingerprint) {
  return [options, fingerprint](int) -> batch::ClipRunner {
    auto predictor = std::make_shared<Predictor>(load_predictor(options.model));
    const pipeline::LoadSegmenter segmenter = options.semantics.loader();  // each job its own, loaded on first use
    return [options, predictor, segmenter, fingerprint](const batch::ClipEntry& clip, const std::filesystem::path& out,
                                                        int threads, std::FILE* log) {
      RunOptions o = options;
      o.model.threads = threads;
      o.parts.fingerprint = fingerprint(clip);  // a long clip's parts in its partial folder resume, as `run`'s do
      const RunSummary s = run_clip({pipeline::given(*predictor), segmenter}, clip.source, o, out, log);
      return batch::ClipFigures{s.frames, s.windows};
    };
  };
}

std::string run_options_text(const CLI::App& cmd) {
  static const std::set<std::string> ignored = {"--out", "--shard", "--shards", "--jobs", "--threads", "--model", "--help"};
  std::string values;
  for (const CLI::Option* opt : cmd.get_options()) {
    const std::string name = opt->get_name();
    if (opt->get_positional() || ignored.count(name)) continue;
    values += name + "=";
    if (opt->count() == 0) values += "(default)";
    for (const std::string& v : opt->results()) values += v + ",";
    values += "\n";
  }
  return values;
}

batch::Fingerprinter run_fingerprinter(const RunOptions& options, const CLI::App& cmd) {
  const std::string values = run_options_text(cmd);
  const std::string weights = load_predictor(options.model).info().fingerprint;
  return [weights, values](const batch::ClipEntry& clip) { return batch::clip_fingerprint(clip, weights, values); };
}

}  // namespace lfg::app
