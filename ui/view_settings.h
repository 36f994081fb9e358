#pragma once
// The viewer's own view settings: how the camera moves and what the frame panel overlays. What the 3D
// view draws is render::LayerOptions (render/layer_options.h), shared with `lfg4d render`.
#include <array>


namespace lfg::ui {

enum class CameraMode { Orbit, Fly, FollowEgo, ThroughFrame };
inline constexpr std::array<const char*, 4> kCameraModeNames = {"orbit", "fly", "follow ego", "through frame"};

// The frame panel's overlay on the input frame.
enum class FrameOverlay { None, Semantic, Motion, Depth, Confidence };
inline constexpr std::array<const char*, 5> kFrameOverlayNames = {"none", "semantic", "motion", "depth",
                                                                  "confidence"};


}  // namespace lfg::ui
