#include "ui/point_hover.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "recon/instance_track.h"
#include "recon/semantics.h"

namespace lfg::ui {
namespace {
constexpr float kPickRadiusPx = 4;  // how far from the cursor a point may be drawn and still be under it
}

bool PointHover::Key::operator==(const Key& o) const {
  return scene == o.scene && u == o.u && v == o.v && t == o.t && camera == o.camera &&
         options.same_filter(o.options) && options.static_cloud == o.options.static_cloud &&
         options.predicted_cloud == o.options.predicted_cloud && options.dynamic == o.options.dynamic &&
         options.frames == o.options.frames;
}

std::string hover_text(const render::PickedPoint& p, const Scene4D* scene) {
  char line[256];
  std::snprintf(line, sizeof line, "%s, confidence %.2f, %.3g from the camera\n",
                p.label < kNumClasses ? kClassNames[p.label] : "unlabelled", p.confidence, p.distance);
  std::string text = line;
  switch (p.set) {
    case render::PointSet::Static:
      std::snprintf(line, sizeof line, "static: fused from %d frame%s (%d pixels)", p.frames, p.frames == 1 ? "" : "s",
                    p.observations);
      break;
    case render::PointSet::Predicted:
      std::snprintf(line, sizeof line, "predicted static: fused from %d predicted frame%s", p.frames, p.frames == 1 ? "" : "s");
      break;
    case render::PointSet::Moving:
      if (p.is_future)
        std::snprintf(line, sizeof line, "moving, in frame %d as predicted from frame %d", p.frame_index, p.predicted_from);
      else
        std::snprintf(line, sizeof line, "moving, in observed frame %d", p.frame_index);
      break;
  }
  text += line;
  if (p.set == render::PointSet::Moving && p.instance >= 0) text += ", object " + std::to_string(p.instance);
  if (p.set == render::PointSet::Moving && scene && p.instance >= 0 && p.instance < static_cast<int>(scene->instances.size())) {
    const DynamicInstance& inst = scene->instances[p.instance];
    const InstanceTrack t = instance_track(inst);
    const char* name = inst.label < kNumClasses ? kClassNames[inst.label] : "unlabelled";
    if (scene->metric())  // metres: the speed a driver reads
      std::snprintf(line, sizeof line, "\nobject %d: %s, %.3g km/h over %.3g m (frames %d-%d)", p.instance, name,
                    3.6 * t.speed, t.length, t.first_frame, t.last_frame);
    else
      std::snprintf(line, sizeof line, "\nobject %d: %s, %.3g units/s over %.3g units (frames %d-%d)", p.instance, name,
                    t.speed, t.length, t.first_frame, t.last_frame);
    text += line;
  }
  return text;
}

std::optional<render::PickedPoint> point_under_cursor(const Scene4D& scene, const render::LayerOptions& options,
                                                      const VisibleAt& visible, const render::SceneScale& scale,
                                                      const render::Camera& camera, float u, float v) {
  const render::Ray ray = render::pixel_ray(camera, u, v);
  const float tolerance = std::acos(std::clamp(ray.direction.dot(render::pixel_ray(camera, u + kPickRadiusPx, v).direction), -1.0f, 1.0f));
  return render::pick_point(scene, options, visible, scale, ray, tolerance);
}

void PointHover::show(const Scene4D& scene, const render::LayerOptions& options, const VisibleAt& visible,
                      const render::SceneScale& scale, const render::Camera& camera, float u, float v, double t) {
  const Key key{&scene, u, v, t, camera.cam_to_world, options};
  if (!(key == key_)) {
    key_ = key;
    picked_ = point_under_cursor(scene, options, visible, scale, camera, u, v);
  }
  if (!picked_) return;
  ImGui::BeginTooltip();
  ImGui::TextUnformatted(hover_text(*picked_, &scene).c_str());
  ImGui::EndTooltip();
}

}  // namespace lfg::ui
