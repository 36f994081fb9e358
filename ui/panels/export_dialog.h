#pragma once
// The export dialog (the layers panel's "Export..." opens it): the folder, the formats, the SH degree, and
// the files the last export wrote. The export runs as a background job of the viewer's.
#include <filesystem>
#include <string>

#include "splat/export_all.h"
#include "ui/panel.h"

namespace lfg::ui {

class ExportDialog final : public Panel {
 public:
  explicit ExportDialog(const std::filesystem::path& folder);  // the folder to start with
  const char* name() const override { return "Export"; }
  void draw(PanelContext& context) override;

 private:
  std::string folder_;
  splat::ExportOptions options_;
};

}  // namespace lfg::ui
