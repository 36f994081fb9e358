#pragma once
// Which drawn point lies under the cursor, for the viewer's hover read-out (class, confidence,
// distance, where the point came from). It searches exactly the points the scene's 3D picture draws
// at t (render/scene_layers.h drawn_point_sets and draws_point), so a hidden class or a floater is
// never reported. Plain CPU code, no GL.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "recon/scene.h"
#include "recon/scene_at_time.h"
#include "render/camera.h"
#include "render/layer_options.h"
#include "render/scene_layers.h"
#include "render/scene_scale.h"

namespace lfg::render {

struct PickedPoint {
  PointSet set = PointSet::Static;
  size_t index = 0;           // into its cloud
  Eigen::Vector3f position{0, 0, 0};
  uint8_t label = 0;
  float confidence = 0;
  uint16_t frames = 0, observations = 0;  // frames that saw it, pixels fused into it
  int frame_index = -1;       // moving points: their frame; -1 for fused points
  bool is_future = false;     // predicted content
  int predicted_from = -1;    // moving points of a predicted frame: the frame it was predicted from
  int instance = -1;          // moving points: their object (Scene4D::instances), -1 when unassigned
  float distance = 0;         // along the ray, from its origin
};

// The nearest point in front along RAY among those within TOLERANCE radians of it (the angle at the
// ray's origin); none when no drawn point is that close.
std::optional<PickedPoint> pick_point(const Scene4D& scene, const LayerOptions& options, const VisibleAt& visible,
                                      const SceneScale& scale, const Ray& ray, float tolerance);

}  // namespace lfg::render
