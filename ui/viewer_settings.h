#pragma once
// What the viewer remembers between runs: the layer options, the camera mode, the files opened last and
// where the user moved or resized panels, in one JSON file ($XDG_CONFIG_HOME/lfg4d/viewer.json, else ~/.config/lfg4d/viewer.json).
// A missing file gives the defaults; an unreadable one too, with a warning, so a bad settings file
// never stops the viewer. Plain C++ (no ImGui).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "ui/panel_layout.h"
#include "ui/viewer_state.h"

namespace lfg::ui {

inline constexpr size_t kRecentFiles = 8;

struct ViewerSettings {
  render::LayerOptions layers;
  CameraMode camera_mode = CameraMode::FollowEgo;
  std::vector<std::string> recent;  // most recent first, at most kRecentFiles, no duplicates
  std::map<std::string, PanelRect> panels;  // the panels moved from their slots, by name (PanelLayout::moved)
};

// Puts PATH (made absolute) first in RECENT, keeping at most kRecentFiles and no duplicates.
void remember_recent(std::vector<std::string>& recent, const std::filesystem::path& path);

std::filesystem::path default_settings_file();
ViewerSettings load_settings(const std::filesystem::path& file);
// Written atomically (temporary file, then rename); the folder is created.
void save_settings(const ViewerSettings& settings, const std::filesystem::path& file);

}  // namespace lfg::ui
