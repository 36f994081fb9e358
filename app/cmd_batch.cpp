// `lfg4d batch MANIFEST --out DIR`: `lfg4d run` over many clips (recon/batch), resumable, sharded by
// --shard or the scheduler's environment (Slurm job arrays, Kubernetes Indexed Jobs), K clips at once.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "app/batch_jobs.h"
#include "app/commands.h"
#include "app/number_checks.h"
#include "recon/atomic_file.h"
#include "recon/batch/batch_summary.h"
#include "recon/batch/manifest.h"
#include "recon/batch/shard.h"
#include "recon/error.h"

namespace lfg::app {
namespace {

struct BatchCommand {
  std::string manifest, out, shard;
  int shards = 0, jobs = 1;
  RunOptions run;
};

// Every path the batch reads. A folder manifest itself is not among them: --out may be a new entry of
// it (the batch then skips it as a clip), as long as it is none of the clips, in none and holds none.
std::vector<std::pair<std::string, std::string>> batch_inputs(const BatchCommand& c,
                                                              const std::vector<batch::ClipEntry>& clips) {
  std::vector<std::pair<std::string, std::string>> inputs;
  if (!std::filesystem::is_directory(c.manifest)) inputs.push_back({"the manifest", c.manifest});
  for (const batch::ClipEntry& clip : clips) {
    inputs.push_back({"the clip", clip.entry.string()});
    inputs.push_back({"the clip", clip.source.string()});
    inputs.push_back({"the ground truth", clip.ground_truth.string()});
  }
  return inputs;
}

void run_batch_command(const BatchCommand& c, const CLI::App& cmd) {
  const std::optional<std::string> shard_flag = cmd.count("--shard") ? std::optional(c.shard) : std::nullopt;
  const batch::Shard shard = batch::detect_shard(shard_flag, c.shards, batch::process_environment());
  const std::vector<batch::ClipEntry> clips = batch::read_manifest(c.manifest, c.out);  // --out may lie among the clips
  refuse_output_folder_among_inputs("--out", c.out, batch_inputs(c, clips));
  const std::vector<size_t> positions = batch::shard_positions(clips.size(), shard);
  batch::BatchOptions options;
  options.out = c.out;
  options.jobs = c.jobs;
  options.threads = c.run.model.threads;
  const batch::Fingerprinter fingerprint = run_fingerprinter(c.run, cmd);
  const batch::BatchResult result =
      batch::run_batch(clips, positions, shard, fingerprint, run_clip_factory(c.run, fingerprint), options);
  std::cout << batch::summary_table(result);
  const std::filesystem::path summary = batch::summary_path(c.out, shard);
  write_file_atomic(summary, batch::summary_json(result).dump(1) + "\n");
  std::cout << "wrote " << summary.string() << "\n";
  if (const int failed = result.count("failed"); failed > 0)
    throw Error(std::to_string(failed) + " of " + std::to_string(result.clips.size()) +
                " clips failed (the table above says why; their partial folders are under " + c.out + "/.partial)");
}

}  // namespace

void add_batch(CLI::App& root) {
  auto* cmd = root.add_subcommand("batch", "Run many clips (a manifest), resumably, sharded across machines");
  auto c = std::make_shared<BatchCommand>();
  cmd->add_option("manifest", c->manifest, "Text file with one clip path per line, or a folder of clips")
      ->required()->check(CLI::ExistingPath);
  cmd->add_option("--out", c->out, "Output folder: one folder per clip, named after it")->required();
  cmd->add_option("--shard", c->shard, "Take clips I, I+N, I+2N, ... of the manifest (I counts from 0; default: "
                                       "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT, or JOB_COMPLETION_INDEX with --shards)");
  cmd->add_option("--shards", c->shards, "Number of shards N for a Kubernetes Indexed Job (its completions)")
      ->check(positive_number());
  cmd->add_option("--jobs", c->jobs, "Clips run at once, --threads divided between them")
      ->capture_default_str()->check(positive_number());
  add_run_options(*cmd, c->run);
  cmd->footer("Every run option applies to each clip. A clip whose folder records the same inputs, weights and options\n"
              "is skipped; a failing clip is reported and the others carry on (exit 1 at the end). Prints a table and\n"
              "writes OUT/batch_summary.json (OUT/batch_summary.shard-I-of-N.json for a shard). See docs/batches.md.");
  cmd->callback([c, cmd] { run_batch_command(*c, *cmd); });
}

}  // namespace lfg::app
