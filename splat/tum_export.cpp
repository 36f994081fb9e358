#include "splat/tum_export.h"

#include "recon/atomic_file.h"
#include "splat/camera_poses.h"
#include "splat/number_text.h"

namespace lfg::splat {

size_t write_tum_trajectory(const std::filesystem::path& path, const Scene4D& scene, bool future) {
  const std::vector<const SceneCamera*> cameras = cameras_per_frame(scene, future);
  std::string text = future ? "# lfg4d predicted camera poses (latest prediction of each frame)\n"
                            : "# lfg4d observed camera poses\n";
  text += "# timestamp tx ty tz qx qy qz qw (camera-to-world, OpenCV camera axes)\n";
  for (const SceneCamera* camera : cameras) {
    const Eigen::Vector3d t = pose_centre(camera->cam_to_world);
    const Eigen::Quaterniond q = pose_rotation(camera->cam_to_world);
    append_number(text, camera->time);
    for (double value : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
      text += ' ';
      append_number(text, static_cast<float>(value));
    }
    text += '\n';
  }
  write_file_atomic(path, text);
  return cameras.size();
}

}  // namespace lfg::splat
