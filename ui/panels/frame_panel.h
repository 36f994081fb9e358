#pragma once
// The frame panel on the right: the input frame at the cursor with an overlay; a predicted frame gets a
// dashed red outline and says which observed frame it was predicted from; while a clip is predicted, a
// decoded frame no window holds yet is shown as decoded and marked as waiting for the model.
#include <cstdint>

#include "ui/frame_overlay.h"
#include "ui/gl_texture.h"
#include "ui/panel.h"

namespace lfg::ui {

class FramePanel final : public Panel {
 public:
  const char* name() const override { return "Frame"; }
  Dock dock() const override { return Dock::Right; }
  void draw(PanelContext& context) override;

 private:
  void draw_frame_image(PanelContext& context, bool predicted);  // frame_texture_ across the panel, outlined when PREDICTED

  ImageTexture frame_texture_;
  int frame_camera_ = -2;   // the scene camera frame_texture_ holds, or -2
  int frame_decoded_ = -1;  // the decoded frame it holds (index into the decoded frames), or -1
  FrameOverlay frame_overlay_ = FrameOverlay::None;
  uint64_t generation_ = 0;  // the PanelContext::shown_generation those indices belong to
};

}  // namespace lfg::ui
