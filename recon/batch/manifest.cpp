#include "recon/batch/manifest.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "recon/clip.h"
#include "recon/error.h"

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

bool holds_frames(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && is_frame_image(e.path())) return true;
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

std::string trimmed(const std::string& line) {
  const size_t begin = line.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  return line.substr(begin, line.find_last_not_of(" \t\r") - begin + 1);
}

}  // namespace

fs::path resolve_clip(const fs::path& entry) {
  std::error_code ec;
  if (fs::is_regular_file(entry, ec)) return entry;
  if (!fs::is_directory(entry, ec)) throw file_error(entry.string(), "no such video file or folder");
  if (holds_frames(entry)) return entry;
  std::vector<fs::path> videos, frame_folders;
  for (const auto& e : fs::directory_iterator(entry)) {
    if (is_hidden(e.path())) continue;
    if (e.is_regular_file() && is_video(e.path())) videos.push_back(e.path());
    else if (e.is_directory() && holds_frames(e.path())) frame_folders.push_back(e.path());
  }
  if (videos.size() == 1 && frame_folders.empty()) return videos[0];
  if (frame_folders.size() == 1 && videos.empty()) return frame_folders[0];
  throw file_error(entry.string(), "is no clip: it holds " + std::to_string(videos.size()) + " videos and " +
                                       std::to_string(frame_folders.size()) +
                                       " folders of frames (a clip folder holds frames, one video or one folder of frames)");
}

fs::path find_ground_truth(const fs::path& source) {
  std::vector<fs::path> folders;
  if (fs::is_directory(source)) folders = {source, source.parent_path()};
  else folders = {source.parent_path()};
  for (const fs::path& folder : folders)
    for (const char* name : {"gt.npz", "poses.txt"})
      if (fs::is_regular_file(folder / name)) return folder / name;
  return {};
}

std::vector<ClipEntry> read_manifest(const fs::path& manifest, const fs::path& skip) {
  const std::string where = manifest.string();
  std::vector<std::pair<fs::path, std::string>> entries;  // path, name
  std::vector<std::string> labels;                         // how messages name each entry
  if (fs::is_directory(manifest)) {
    std::vector<fs::path> paths;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(manifest))
      if (!is_hidden(e.path()) && (e.is_directory() || (e.is_regular_file() && is_video(e.path()))) &&
          !(!skip.empty() && fs::equivalent(e.path(), skip, ec)))
        paths.push_back(e.path());
    std::sort(paths.begin(), paths.end());
    for (const fs::path& p : paths) {
      entries.emplace_back(p, folder_name(fs::is_directory(p) ? p.filename().string() : p.stem().string()));
      labels.push_back(where + ": " + p.filename().string());
    }
  } else {
    std::ifstream in(manifest);
    if (!in) throw file_error(where, "cannot be read (a manifest is a text file of clip paths, or a folder)");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      const std::string text = trimmed(line);
      if (text.empty() || text[0] == '#') continue;
      const fs::path written(text);
      entries.emplace_back(written.is_absolute() ? written : manifest.parent_path() / written, name_from_path(written));
      labels.push_back(where + ":" + std::to_string(number));
    }
  }
  std::vector<ClipEntry> clips;
  std::map<std::string, std::string> by_name, by_source;  // -> label
  for (size_t i = 0; i < entries.size(); ++i) {
    ClipEntry clip;
    try {
      clip.source = resolve_clip(entries[i].first);
    } catch (const Error& e) {
      throw Error(labels[i] + ": " + e.what());
    }
    clip.name = entries[i].second;
    clip.ground_truth = find_ground_truth(clip.source);
    const std::string canonical = fs::weakly_canonical(clip.source).string();
    if (auto [it, fresh] = by_source.emplace(canonical, labels[i]); !fresh)
      throw Error(labels[i] + ": " + clip.source.string() + " is listed twice (also at " + it->second + ")");
    if (clip.name.empty() || clip.name == "." || clip.name == "..")
      throw Error(labels[i] + ": gives no usable output folder name");
    if (auto [it, fresh] = by_name.emplace(clip.name, labels[i]); !fresh)
      throw Error(labels[i] + ": its output folder '" + clip.name + "' is also " + it->second + "'s");
    clips.push_back(std::move(clip));
  }
  if (clips.empty()) throw file_error(where, "lists no clips");
  return clips;
}

}  // namespace lfg::batch
