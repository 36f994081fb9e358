#pragma once
// The files by which a batch's own outputs are known (recon/batch/batch_run.h), so that nothing a
// batch wrote is ever read back as a clip and nothing it did not write is ever replaced.
#include <filesystem>

namespace lfg::batch {

inline constexpr const char* kClipRecordName = "batch_clip.json";        // in a finished clip's folder
inline constexpr const char* kPartialMarkName = "batch_fingerprint.txt";  // in a partial clip's folder
inline constexpr const char* kPartialFolderName = ".partial";            // in OUT: clips being computed

// A finished clip's folder (it holds batch_clip.json), or a batch's OUT (a batch_summary*.json or
// .partial in it). A link is never one: the batch writes folders, not links.
bool is_batch_clip_folder(const std::filesystem::path& dir);
bool is_batch_output_folder(const std::filesystem::path& dir);

}  // namespace lfg::batch
