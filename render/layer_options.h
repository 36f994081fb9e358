#pragma once
// What the 3D picture of a scene shows and how: the one set of layer options of `lfg4d render` and the
// viewer's layers panel, with the point colourings and the filter rule (confidence threshold, hidden
// classes). Plain data.
#include <array>
#include <bitset>
#include <cstdint>
#include <string>

#include "recon/semantics.h"

namespace lfg::render {

enum class PointColoring { Rgb, Semantic, Depth, Confidence, Motion, ObservedPredicted };
// How the viewer's panel labels each colouring, in enum order.
inline constexpr std::array<const char*, 6> kPointColoringLabels = {
    "RGB", "semantic class", "depth", "confidence", "motion", "observed / predicted"};
const char* point_coloring_name(PointColoring c);  // the command line's name: rgb, semantic, ...
PointColoring parse_point_coloring(const std::string& text);  // throws lfg::Error on unknown names

// Which frames' content is drawn: both, only what the model observed, or only what it predicted (the
// predicted cloud, predicted frames' moving things, frustums and paths).
enum class FrameFilter { All, Observed, Predicted };
inline constexpr std::array<const char*, 3> kFrameFilterLabels = {"all frames", "observed only", "predicted only"};
const char* frame_filter_name(FrameFilter f);              // all, observed, predicted
FrameFilter parse_frame_filter(const std::string& text);  // throws lfg::Error on unknown names

struct LayerOptions {
  bool static_cloud = true;
  bool predicted_cloud = false;  // the static points fused from predicted frames (Scene4D::predicted_cloud)
  bool dynamic = true;
  bool as_splats = false;  // draw the static cloud and dynamic parts as Gaussian splats, not points
  bool cameras = true;     // frustums, the current one larger with its frame image
  bool all_frustums = false;  // every frame's frustum, not only those within a few frames of t
  bool trajectory = true;  // observed path blue, each window's predicted future red
  bool instances = true;   // boxes and trails of moving things
  bool grid = true;
  bool sky = true;         // the scene's sky map (Scene4D::sky) behind everything
  PointColoring color = PointColoring::Rgb;
  FrameFilter frames = FrameFilter::All;
  float confidence_threshold = 0;  // probability in [0,1]; points below it are hidden
  float point_size = 2;            // pixels
  float splat_scale = 1;           // multiplies every Gaussian's scale
  // Floaters: points farther from the scene's centre than this many times its robust radius
  // (render/scene_scale.h: half the diagonal of the static cloud's 5th..95th percentile box, grown to
  // hold every camera) are hidden; 0 shows them. Points at a model's sky depth land there.
  float max_distance = 3;
  // Sky is hidden by default: a first picture should be the street, not a wall of sky points.
  std::bitset<kNumClasses> hidden_classes{1u << static_cast<int>(SemanticClass::Sky)};

  // Whether a point of class LABEL and confidence CONF passes the class and confidence filters.
  bool shows(uint8_t label, float confidence) const {
    return confidence >= confidence_threshold && !(label < kNumClasses && hidden_classes[label]);
  }
  // The filters changed since OTHER (the viewer rebuilds its filtered buffers only then).
  bool same_filter(const LayerOptions& other) const {
    return confidence_threshold == other.confidence_threshold && hidden_classes == other.hidden_classes &&
           max_distance == other.max_distance;
  }
};

// FROM with the overlays and the drawing of `render`'s --overlays auto and --draw auto (the viewer's
// exported video starts from the view's layers): through a frame's camera, or one that rides with the
// ego car as a follow path does (THROUGH_FRAME), splats and no overlays, where points leave gaps and
// frustums would frame the image; points and overlays from anywhere else.
LayerOptions automatic_layers(bool through_frame, LayerOptions from = {});

}  // namespace lfg::render
