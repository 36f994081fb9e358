#include "recon/batch/manifest.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <set>

#include "recon/atomic_file.h"
#include "recon/batch/output_layout.h"
#include "recon/clip.h"
#include "recon/error.h"
#include "recon/file_read.h"

namespace lfg::batch {
namespace fs = std::filesystem;

namespace {

bool is_video(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  static const std::set<std::string> videos = {".mp4", ".mov", ".mkv", ".avi", ".webm", ".m4v", ".mpg", ".mpeg", ".ts"};
  return videos.count(ext) > 0;
}

bool is_hidden(const fs::path& p) { return p.filename().string().rfind('.', 0) == 0; }

// A folder's entries; throws naming it when it cannot be listed (no permission, say).
std::vector<fs::directory_entry> entries_of(const fs::path& dir) {
  std::vector<fs::directory_entry> entries;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) entries.push_back(*it);
  if (ec) throw file_error(printable_excerpt(dir.string(), 240), "cannot be listed: " + ec.message());
  return entries;
}

bool holds_frames(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : entries_of(dir))
    if (e.is_regular_file(ec) && is_frame_image(e.path())) return true;
  return false;
}

// Letters, digits, '.', '-' and '_' kept; anything else becomes '_' (a folder name on every system).
std::string folder_name(const std::string& text) {
  std::string name = text;
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_')) c = '_';
  return name;
}

// "a/b/c.mp4" -> "a_b_c"; "." and ".." components dropped.
std::string name_from_path(const fs::path& written) {
  std::string name;
  const fs::path normal = written.lexically_normal();
  for (auto it = normal.begin(); it != normal.end(); ++it) {
    const std::string part = std::next(it) == normal.end() && is_video(*it) ? it->stem().string() : it->string();
    if (part.empty() || part == "." || part == ".." || part == "/") continue;
    name += (name.empty() ? "" : "_") + part;
  }
  return folder_name(name);
}

// Paths from a manifest may hold any bytes: messages quote them with control bytes escaped.
std::string printable_path(const fs::path& path) { return printable_excerpt(path.string(), 240); }

std::string trimmed(const std::string& line) {
  const size_t begin = line.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return line.substr(begin, line.find_last_not_of(" \t\r") - begin + 1);
}

}  // namespace

fs::path resolve_clip(const fs::path& entry) {
  const std::string where = printable_path(entry);
  std::error_code ec;
  if (fs::is_regular_file(entry, ec)) return entry;
  if (!fs::is_directory(entry, ec)) throw file_error(where, "no such video file or folder");
  // A batch's output holds frame-like PNGs (figure.png): read back as a clip it would be overwritten.
  if (is_batch_clip_folder(entry) || is_batch_output_folder(entry))
    throw file_error(where, "is the output of an lfg4d batch, not a clip");
  if (holds_frames(entry)) return entry;
  std::vector<fs::path> videos, frame_folders;
  for (const auto& e : entries_of(entry)) {
    if (is_hidden(e.path())) continue;
    if (e.is_regular_file(ec) && is_video(e.path())) videos.push_back(e.path());
    else if (e.is_directory(ec) && !is_batch_clip_folder(e.path()) && holds_frames(e.path())) frame_folders.push_back(e.path());
  }
  if (videos.size() == 1 && frame_folders.empty()) return videos[0];
  if (frame_folders.size() == 1 && videos.empty()) return frame_folders[0];
  throw file_error(where, "is no clip: it holds " + std::to_string(videos.size()) + " videos and " +
                              std::to_string(frame_folders.size()) +
                              " folders of frames (a clip folder holds frames, one video or one folder of frames)");
}

fs::path find_ground_truth(const fs::path& source) {
  std::vector<fs::path> folders;
  std::error_code ec;
  if (fs::is_directory(source, ec)) folders = {source, source.parent_path()};
  else folders = {source.parent_path()};
  for (const fs::path& folder : folders)
    for (const char* name : {"gt.npz", "poses.txt"})
      if (fs::is_regular_file(folder / name, ec)) return folder / name;
  return {};
}

std::vector<ClipEntry> read_manifest(const fs::path& manifest, const fs::path& skip) {
  const std::string where = printable_path(manifest);
  std::vector<ClipEntry> clips;
  std::map<std::string, std::string> by_name, by_source;  // -> label
  // Each entry is resolved as it is read, so a manifest of nonsense stops at its first line instead
  // of being held in memory whole.
  auto add = [&](const fs::path& entry, const std::string& name, const std::string& label) {
    ClipEntry clip;
    clip.entry = entry;
    try {
      clip.source = resolve_clip(entry);
    } catch (const Error& e) {
      throw Error(label + ": " + e.what());
    }
    clip.name = name;
    clip.ground_truth = find_ground_truth(clip.source);
    std::error_code ec;
    const fs::path canonical_path = fs::weakly_canonical(clip.source, ec);
    const std::string canonical = (ec ? clip.source : canonical_path).string();
    if (auto [it, fresh] = by_source.emplace(canonical, label); !fresh)
      throw Error(label + ": " + printable_path(clip.source) + " is listed twice (also at " + it->second + ")");
    if (clip.name.empty() || clip.name == "." || clip.name == "..") throw Error(label + ": gives no usable output folder name");
    if (auto [it, fresh] = by_name.emplace(clip.name, label); !fresh)
      throw Error(label + ": its output folder '" + clip.name + "' is also " + it->second + "'s");
    clips.push_back(std::move(clip));
  };
  std::error_code ec;
  if (fs::is_directory(manifest, ec)) {
    std::vector<fs::path> paths;
    for (const auto& e : entries_of(manifest)) {
      if (is_hidden(e.path()) || !(e.is_directory(ec) || (e.is_regular_file(ec) && is_video(e.path())))) continue;
      // The batch's own --out while it holds no file yet (its output is skipped below): a clip there
      // is taken as one, and lfg4d batch then refuses --out for being a clip.
      if (!skip.empty() && fs::equivalent(e.path(), skip, ec) && holds_only_folders(e.path())) continue;
      if (is_batch_output_folder(e.path())) {  // an earlier batch's --out among the clips
        spdlog::info("{}: skipping {}, the output of an lfg4d batch", where, printable_path(e.path().filename()));
        continue;
      }
      paths.push_back(e.path());
    }
    std::sort(paths.begin(), paths.end());
    for (const fs::path& p : paths)
      add(p, folder_name(fs::is_directory(p, ec) ? p.filename().string() : p.stem().string()),
          where + ": " + printable_path(p.filename()));
  } else {
    // Refuses FIFOs and devices (which never end) and files too large to be a list of clips.
    const std::string text = read_text_file(manifest, kMaxManifestBytes);
    size_t begin = 0;
    for (int number = 1; begin < text.size(); ++number) {
      const size_t end = std::min(text.find('\n', begin), text.size());
      const std::string line = trimmed(text.substr(begin, end - begin));
      begin = end + 1;
      if (line.empty() || line[0] == '#') continue;
      const std::string label = where + ":" + std::to_string(number);
      // A path stops at a NUL byte: the rest of the line would silently name another file.
      if (line.find('\0') != std::string::npos) throw Error(label + ": holds a NUL byte (a manifest is text)");
      const fs::path written(line);
      add(written.is_absolute() ? written : manifest.parent_path() / written, name_from_path(written), label);
    }
  }
  if (clips.empty()) throw file_error(where, "lists no clips");
  return clips;
}

}  // namespace lfg::batch
