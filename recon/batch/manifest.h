#pragma once
// The clips of a batch (`lfg4d batch MANIFEST`): a text file with one clip path per line, or a folder
// whose entries are the clips. A clip is a video file, a folder of frames, or a folder holding exactly
// one video (the layout `lfg4d synth` writes) or exactly one folder of frames (KITTI's image_l).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lfg::batch {

struct ClipEntry {
  std::filesystem::path source;        // what load_clip reads: a video file or a folder of frames
  std::string name;                    // its output folder under the batch's --out, unique in the batch
  std::filesystem::path ground_truth;  // gt.npz or KITTI poses.txt beside the clip; empty when none
  std::filesystem::path entry;         // what the manifest lists: source, or the clip folder holding it
};

// A list manifest larger than this is refused (a million clips take about 100 MB of paths).
inline constexpr uint64_t kMaxManifestBytes = 256ull << 20;

// A manifest file: one path per line (blank lines and lines starting with '#' skipped; relative paths
// are relative to the manifest's folder), names from the path as written ("a/b.mp4" -> "a_b"). A
// folder: its entries in name order (hidden ones, and files that are neither videos nor folders,
// skipped), each named after itself. Throws lfg::Error naming the manifest (and line) for an entry
// that is no clip, a clip listed twice, two clips that would share an output folder, or no clips; for
// a list that is no regular file (a FIFO, /dev/zero), larger than kMaxManifestBytes, or has a NUL
// byte in a line. Messages quote paths with control bytes escaped. A folder manifest's entry that is
// `skip` (the batch's own output folder) while it holds no file, or any batch's output, is not a clip.
std::vector<ClipEntry> read_manifest(const std::filesystem::path& manifest, const std::filesystem::path& skip = {});

// What load_clip should read for a manifest entry (see the header comment); throws lfg::Error naming
// the path when it is none of those, or a batch's output (recon/batch/output_layout.h).
std::filesystem::path resolve_clip(const std::filesystem::path& entry);

// gt.npz, then poses.txt, in the clip's folder (a video's folder, or the folder of frames) or, for a
// folder of frames, its parent (KITTI: image_l/ beside poses.txt); empty when there is none.
std::filesystem::path find_ground_truth(const std::filesystem::path& source);

}  // namespace lfg::batch
