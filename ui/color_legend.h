#pragma once
// The 3D view's legend for the point colouring in use: what orange and grey mean in motion colouring,
// the confidence and depth colour bars with their ends, observed blue and predicted red. Drawn with
// ImGui's draw list over the view's bottom-left corner; nothing for RGB and semantic colouring (the
// layers panel lists the classes with their colours).
#include <imgui.h>

#include "render/layer_options.h"

namespace lfg::ui {

// BOTTOM_LEFT: the view's bottom-left corner in display pixels. DEPTH_RANGE: scene units of the depth
// bar's far end (twice the scene's radius, render/scene_layers.h).
void draw_color_legend(ImDrawList* draw, ImVec2 bottom_left, render::PointColoring coloring, float depth_range);

}  // namespace lfg::ui
