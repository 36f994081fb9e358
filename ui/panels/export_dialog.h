#pragma once
// The export dialog (the layers panel's "Export..." opens it): the folder, the formats, the SH degree, and
// the files the last export wrote. The export runs as a background job of the viewer's. A follow-camera
// video of the scene (follow.mp4, `lfg4d render --video`'s) is made here a few frames per UI frame, on
// the viewer's GL context (render/scene_video.h says why not on a worker), and goes on while the dialog
// is closed.
#include <filesystem>
#include <memory>
#include <string>

#include "render/scene_video.h"

#include "splat/export_all.h"
#include "ui/panel.h"
#include "ui/scene_source.h"

namespace lfg::ui {

class ExportDialog final : public Panel {
 public:
  explicit ExportDialog(const std::filesystem::path& folder);  // the folder to start with
  const char* name() const override { return "Export"; }
  void draw(PanelContext& context) override;

 private:
  // Renders video frames for about a UI frame's time; when the last is done, writes the file.
  void advance_video(PanelContext& context);

  std::string folder_;
  splat::ExportOptions options_;
  bool video_ = false;
  int video_size_ = 1, video_fps_ = 2;  // indices into the dialog's sizes and rates: 960x540, 30 fps
  std::shared_ptr<const LoadedScene> video_scene_;  // what the running video shows, held alive
  std::unique_ptr<render::SceneVideo> video_job_;
  std::filesystem::path video_path_;
  std::string video_format_;   // the running video's rate and size ("at 30 fps, 960x540"): the combos may change
  std::string video_written_;  // what the last video was, for the dialog's list
};

}  // namespace lfg::ui
