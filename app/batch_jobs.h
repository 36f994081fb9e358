#pragma once
// The app's side of recon/batch: how `lfg4d batch` and `lfg4d bench batch` run one clip (run_clip, the
// pipeline of `lfg4d run`) and fingerprint it (the weights and the values of the run options).
#include <CLI/CLI.hpp>

#include "app/run_clip.h"
#include "recon/batch/batch_run.h"

namespace lfg::app {

// Each job loads the weights once and runs its clips with run_clip, logging to the clip's run.log; a clip
// run in parts records FINGERPRINT(clip), so its parts resume in its partial folder.
batch::RunnerFactory run_clip_factory(const RunOptions& options, const batch::Fingerprinter& fingerprint);

// Fingerprints clips under the weights `options` name and the values of every option of `cmd` that can
// change a result: all but the batch's own (--out, --shard, --shards, --jobs), --threads and --model (its
// weights are fingerprinted by content).
batch::Fingerprinter run_fingerprinter(const RunOptions& options, const CLI::App& cmd);
// The options of CMD as text, as they were given (defaults named so), less those that do not change
// what a clip's run writes (--out, --threads, the batch's sharding; --model is the weights' fingerprint).
std::string run_options_text(const CLI::App& cmd);

}  // namespace lfg::app
