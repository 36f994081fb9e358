#pragma once
// The layers panel on the left: open, export, screenshot and help buttons, the open field with the recent
// files, the status line; which layers are drawn, their colours and filters, the classes shown; the
// camera mode and the measuring tool on or off; and what the scene holds.
#include <string>

#include "ui/panel.h"

namespace lfg::ui {

class LayersPanel final : public Panel {
 public:
  const char* name() const override { return "Layers"; }
  Dock dock() const override { return Dock::Left; }
  void draw(PanelContext& context) override;

 private:
  void draw_open(PanelContext& context);
  static void draw_layers(render::LayerOptions& layers);

  std::string open_path_;  // what the open field holds
};

}  // namespace lfg::ui
