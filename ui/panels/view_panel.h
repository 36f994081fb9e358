#pragma once
// The 3D view in the middle: the scene drawn offscreen and shown as an image, orbit / pan / zoom / fly
// with the mouse and keys, a click on a frustum to look through that frame (with the measuring tool on:
// on a point to measure it), a hover read-out, the rulers' labels, the status band and the colour legend. It is the backdrop: fixed in its slot, never brought in front of a panel.
#include "ui/camera_controller.h"
#include "ui/panel.h"
#include "ui/point_hover.h"

namespace lfg::ui {

class ViewPanel final : public Panel {
 public:
  const char* name() const override { return "3D view"; }
  Dock dock() const override { return Dock::Center; }
  void draw(PanelContext& context) override;

 private:
  void handle_mouse_and_keys(PanelContext& context, const PanelRect& r);
  void click(PanelContext& context, const PanelRect& r);
  void pick_frustum(PanelContext& context, const PanelRect& r);
  void pick_measure_point(PanelContext& context, const PanelRect& r);
  void draw_ruler_labels(PanelContext& context, const PanelRect& r);
  void draw_picture(PanelContext& context, const PanelRect& r, int cursor_camera);

  CameraController controller_;
  PointHover hover_;
  double fps_ = 0;
};

}  // namespace lfg::ui
