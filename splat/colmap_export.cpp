#include "splat/colmap_export.h"

#include <cstdio>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/png_file.h"
#include "splat/camera_poses.h"
#include "splat/number_text.h"

namespace lfg::splat {
namespace fs = std::filesystem;

namespace {

void append_numbers(std::string& text, std::initializer_list<double> values) {
  for (double value : values) {
    text += ' ';
    append_number(text, static_cast<float>(value));
  }
}

void write_points3d(const fs::path& path, const PointCloud& cloud) {
  AtomicFile file(path);
  std::string text = "# 3D point list with one line of data per point:\n"
                     "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
                     "# Number of points: " + std::to_string(cloud.size()) + ", mean track length: 0\n";
  for (size_t i = 0; i < cloud.size(); ++i) {
    append_number(text, i + 1);
    append_numbers(text, {cloud.position[i].x(), cloud.position[i].y(), cloud.position[i].z()});
    for (int c = 0; c < 3; ++c) {
      text += ' ';
      append_number(text, cloud.color.empty() ? 255 : static_cast<int>(cloud.color[i][c]));
    }
    text += " 0\n";  // reprojection error unknown; no track
    if (text.size() > (1 << 22)) {
      file.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
      text.clear();
    }
  }
  file.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  file.commit();
}

}  // namespace

std::string colmap_image_name(int frame_index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.png", frame_index);
  return name;
}

ColmapSummary write_colmap_model(const fs::path& root, const Scene4D& scene, const ColmapOptions& options) {
  const fs::path sparse = root / "sparse" / "0", images = root / "images";
  const std::vector<const SceneCamera*> cameras = cameras_per_frame(scene, false);
  ColmapSummary summary;
  summary.images = cameras.size();

  std::string cameras_txt = "# Camera list with one line of data per camera:\n"
                            "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
                            "# Number of cameras: " + std::to_string(cameras.size()) + "\n";
  std::string images_txt = "# Image list with two lines of data per image:\n"
                           "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
                           "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
                           "# Number of images: " + std::to_string(cameras.size()) + ", mean observations per image: 0\n";
  for (size_t i = 0; i < cameras.size(); ++i) {
    const SceneCamera& camera = *cameras[i];
    const std::string id = std::to_string(i + 1), name = colmap_image_name(camera.frame_index);
    const int width = camera.width > 0 ? camera.width : camera.image.cols;
    const int height = camera.height > 0 ? camera.height : camera.image.rows;
    if (!camera.intrinsics.valid() || width <= 0 || height <= 0)
      throw file_error((sparse / "cameras.txt").string(),
                       "frame " + std::to_string(camera.frame_index) + " has no intrinsics or image size");
    // Trainers need WIDTH x HEIGHT to be the image file's size: a frame kept at another resolution than
    // the model's maps gets the intrinsics scaled to it (pixel edges scale, so centres are shifted first).
    const bool own_size = options.write_images && !camera.image.empty();
    const int out_width = own_size ? camera.image.cols : width, out_height = own_size ? camera.image.rows : height;
    const double sx = static_cast<double>(out_width) / width, sy = static_cast<double>(out_height) / height;
    const Intrinsics& k = camera.intrinsics;
    cameras_txt += id + " PINHOLE " + std::to_string(out_width) + " " + std::to_string(out_height);
    append_numbers(cameras_txt, {k.fx * sx, k.fy * sy, (k.cx + 0.5) * sx, (k.cy + 0.5) * sy});
    cameras_txt += '\n';

    // x_cam = R x_world + t with R = R_cᵀ, t = -R_cᵀ c (c the optical centre).
    const Eigen::Quaterniond world_to_cam = pose_rotation(camera.cam_to_world).conjugate();
    const Eigen::Vector3d t = -(world_to_cam * pose_centre(camera.cam_to_world));
    images_txt += id;
    append_numbers(images_txt, {world_to_cam.w(), world_to_cam.x(), world_to_cam.y(), world_to_cam.z(), t.x(), t.y(), t.z()});
    images_txt += " " + id + " " + name + "\n\n";  // the empty line: no 2-D observations
  }
  // Files only once every camera is known to be exportable.
  ensure_writable_dir(sparse);
  for (const SceneCamera* camera : cameras) {
    if (!options.write_images || camera->image.empty()) continue;
    if (summary.images_written == 0) ensure_writable_dir(images);
    write_png(images / colmap_image_name(camera->frame_index), camera->image);
    ++summary.images_written;
  }
  write_file_atomic(sparse / "cameras.txt", cameras_txt);
  write_file_atomic(sparse / "images.txt", images_txt);
  write_points3d(sparse / "points3D.txt", scene.static_cloud);
  summary.points = scene.static_cloud.size();
  return summary;
}

}  // namespace lfg::splat
