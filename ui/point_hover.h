#pragma once
// The 3D view's hover read-out: what the point under the mouse is (class, confidence, distance from
// the view's camera) and where it came from (fused from how many frames, or the moving thing of which
// frame and object, observed or predicted, with the object's class, speed and track length). The search is render/point_pick.h's; this caches it (a
// still mouse over a still picture searches once) and shows it as a tooltip.
#include <optional>
#include <string>

#include "render/camera.h"
#include "render/point_pick.h"

namespace lfg::ui {

// The tooltip's text, e.g. "vehicle, confidence 0.82, 12.3 from the camera\nfused from 5 frames (12 pixels)";
// a moving object's point also says what the object is and how it went (SCENE: the point's scene, for
// its instances; null: not said), e.g. "\nobject 3: vehicle, 2.1/s over 8.4 (frames 12-40)" (world units).
std::string hover_text(const render::PickedPoint& point, const Scene4D* scene = nullptr);

// The drawn point under pixel (U, V) of CAMERA's image (one drawn within a few pixels of it): what the
// hover reads out and what a click of the measuring tool picks.
std::optional<render::PickedPoint> point_under_cursor(const Scene4D& scene, const render::LayerOptions& options,
                                                      const VisibleAt& visible, const render::SceneScale& scale,
                                                      const render::Camera& camera, float u, float v);

class PointHover {
 public:
  // Searches (when anything changed) and shows the tooltip for pixel (U, V) of CAMERA's image.
  void show(const Scene4D& scene, const render::LayerOptions& options, const VisibleAt& visible,
            const render::SceneScale& scale, const render::Camera& camera, float u, float v, double t);

 private:
  struct Key {
    const Scene4D* scene = nullptr;
    float u = -1, v = -1;
    double t = -1;
    Eigen::Matrix4f camera = Eigen::Matrix4f::Zero();
    render::LayerOptions options;
    bool operator==(const Key& o) const;
  };
  Key key_;
  std::optional<render::PickedPoint> picked_;
};

}  // namespace lfg::ui
