#pragma once
// What the layers panel controls: which layers are drawn and how. Plain data the renderer reads each
// frame; the filter rule (confidence threshold, hidden classes) lives here so tests can check it.
#include <array>
#include <bitset>
#include <cstdint>

#include "recon/semantics.h"

namespace lfg::ui {

enum class ColorMode { Rgb, Semantic, Depth, Confidence, Motion, ObservedPredicted };
inline constexpr std::array<const char*, 6> kColorModeNames = {"RGB",        "semantic class", "depth",
                                                               "confidence", "motion",         "observed / predicted"};

enum class CameraMode { Orbit, Fly, FollowEgo, ThroughFrame };
inline constexpr std::array<const char*, 4> kCameraModeNames = {"orbit", "fly", "follow ego", "through frame"};

// The frame panel's overlay on the input frame.
enum class FrameOverlay { None, Semantic, Motion, Depth, Confidence };
inline constexpr std::array<const char*, 5> kFrameOverlayNames = {"none", "semantic", "motion", "depth",
                                                                  "confidence"};

struct LayerSettings {
  bool static_cloud = true;
  bool predicted_cloud = false;  // the static points fused from predicted frames (Scene4D::predicted_cloud)
  bool dynamic = true;
  bool as_splats = false;  // draw the static cloud and dynamic parts as Gaussian splats, not points
  bool cameras = true;
  bool trajectory = true;
  bool instances = true;
  bool grid = true;
  ColorMode color = ColorMode::Rgb;
  float confidence_threshold = 0;  // probability in [0,1]; points below it are hidden
  float point_size = 2;            // pixels
  float splat_scale = 1;           // multiplies every Gaussian's scale
  std::bitset<kNumClasses> hidden_classes;

  // Whether a point of class LABEL and confidence CONF passes the filters.
  bool shows(uint8_t label, float confidence) const {
    return confidence >= confidence_threshold && !(label < kNumClasses && hidden_classes[label]);
  }
  // The filters changed since OTHER (the renderer rebuilds its filtered buffers only then).
  bool same_filter(const LayerSettings& other) const {
    return confidence_threshold == other.confidence_threshold && hidden_classes == other.hidden_classes;
  }
};

}  // namespace lfg::ui
