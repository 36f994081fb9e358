#include "splat/export_all.h"

#include <algorithm>

#include "recon/atomic_file.h"
#include "recon/error.h"
#include "recon/png_file.h"
#include "splat/camera_poses.h"
#include "splat/gltf_splats.h"
#include "splat/ply_3dgs.h"
#include "splat/ply_sequence.h"
#include "splat/point_cloud_ply.h"
#include "splat/sog_file.h"
#include "splat/splat_file.h"
#include "splat/spz_file.h"
#include "splat/tum_export.h"

namespace lfg::splat {
namespace fs = std::filesystem;

namespace {

std::vector<CloudPart> dynamic_parts(const Scene4D& scene, std::vector<std::vector<int32_t>>& instance_ids) {
  std::vector<CloudPart> parts;
  instance_ids.resize(scene.dynamic_frames.size());
  for (size_t f = 0; f < scene.dynamic_frames.size(); ++f) {
    const DynamicFrame& frame = scene.dynamic_frames[f];
    if (frame.points.empty()) continue;
    // Files carry the instance's id, not its index in this run's list.
    for (int32_t index : frame.instance)
      instance_ids[f].push_back(index >= 0 && static_cast<size_t>(index) < scene.instances.size()
                                    ? scene.instances[static_cast<size_t>(index)].id
                                    : -1);
    parts.push_back({&frame.points, frame.frame_index, frame.is_future, &instance_ids[f]});
  }
  return parts;
}

// The observed frames: from the trajectory, or from the moving points when the scene has no cameras.
std::vector<SequenceFrame> observed_frames(const Scene4D& scene) {
  std::vector<SequenceFrame> frames;
  for (const SceneCamera* camera : cameras_per_frame(scene, false)) frames.push_back({camera->frame_index, camera->time});
  if (!frames.empty()) return frames;
  for (const DynamicFrame& frame : scene.dynamic_frames)
    if (!frame.is_future && (frames.empty() || frames.back().frame_index != frame.frame_index))
      frames.push_back({frame.frame_index, frame.time});
  return frames;
}

}  // namespace

const std::vector<SplatFormat>& splat_formats() {
  static const std::vector<SplatFormat> formats = {
      {"ply", "3DGS PLY (splats_static.ply)", &ExportOptions::splat_ply},
      {"splat", ".splat (splats_static.splat)", &ExportOptions::splat_binary},
      {"spz", "SPZ, Niantic (splats_static.spz)", &ExportOptions::splat_spz},
      {"sog", "SOG, PlayCanvas (splats_static.sog)", &ExportOptions::splat_sog},
      {"gltf", "glTF KHR_gaussian_splatting (splats_static.glb)", &ExportOptions::splat_gltf},
      {"lod", "level-of-detail SOG set (splats_lod/lod-meta.json)", &ExportOptions::splat_lod}};
  return formats;
}

void set_splat_formats(ExportOptions& options, const std::string& list) {
  for (const SplatFormat& f : splat_formats()) options.*f.enabled = false;
  std::string known;
  for (const SplatFormat& f : splat_formats()) known += std::string(known.empty() ? "" : ", ") + f.name;
  size_t begin = 0;
  while (begin <= list.size()) {
    const size_t end = std::min(list.find(',', begin), list.size());
    const std::string name = list.substr(begin, end - begin);
    const auto f = std::find_if(splat_formats().begin(), splat_formats().end(),
                                [&](const SplatFormat& format) { return name == format.name; });
    if (f == splat_formats().end()) throw Error("--format: unknown splat format '" + name + "' (known: " + known + ")");
    options.*f->enabled = true;
    begin = end + 1;
  }
}

std::string splat_format_list(const ExportOptions& options) {
  std::string list;
  for (const SplatFormat& f : splat_formats())
    if (options.*f.enabled) list += std::string(list.empty() ? "" : ",") + f.name;
  return list;
}

uint64_t sequence_bytes(const Scene4D& scene, const GaussianScene& splats, const ExportOptions& options) {
  if (!options.sequence || splats.objects.empty()) return 0;
  uint64_t bytes = 0;
  for (const SequenceFrame& frame : observed_frames(scene))
    bytes += ply_3dgs_bytes(splats.dynamic_at_time(frame.time).size() +
                                (options.sequence_with_static ? splats.static_gaussians.size() : 0),
                            options.sh_degree);
  return bytes;
}

namespace {

// The sky map's colours back from premultiplied to straight alpha, what a PNG reader expects.
cv::Mat straight_alpha(const cv::Mat& premultiplied) {
  cv::Mat out = premultiplied.clone();
  for (int row = 0; row < out.rows; ++row)
    for (int col = 0; col < out.cols; ++col) {
      auto& texel = out.at<cv::Vec4b>(row, col);
      if (texel[3] == 0 || texel[3] == 255) continue;
      for (int c = 0; c < 3; ++c) texel[c] = cv::saturate_cast<uint8_t>(texel[c] * 255.0 / texel[3]);
    }
  return out;
}

}  // namespace

std::vector<ExportedFile> export_all(const Scene4D& scene, const GaussianScene& splats, const fs::path& dir,
                                     const ExportOptions& options) {
  ensure_writable_dir(dir);
  std::vector<ExportedFile> out;
  const auto count = [](size_t n, const char* what) { return std::to_string(n) + " " + what; };

  if (options.splat_ply) {
    write_3dgs_ply(dir / "splats_static.ply", splats.static_gaussians, options.sh_degree);
    out.push_back({dir / "splats_static.ply", "3DGS PLY, " + count(splats.static_gaussians.size(), "static splats")});
  }
  if (options.splat_binary) {
    write_splat_file(dir / "splats_static.splat", splats.static_gaussians);
    out.push_back({dir / "splats_static.splat", ".splat, " + count(splats.static_gaussians.size(), "static splats")});
  }
  const std::vector<Gaussian>& stat = splats.static_gaussians;
  if (options.splat_spz) {
    write_spz(dir / "splats_static.spz", stat);
    out.push_back({dir / "splats_static.spz", "SPZ, " + count(stat.size(), "static splats")});
  }
  if (options.splat_sog) {
    write_sog(dir / "splats_static.sog", stat);
    out.push_back({dir / "splats_static.sog", "SOG, " + count(stat.size(), "static splats")});
  }
  if (options.splat_gltf && !stat.empty()) {  // a glTF accessor holds at least one element
    write_gltf_splats(dir / "splats_static.glb", stat);
    out.push_back({dir / "splats_static.glb", "glTF KHR_gaussian_splatting, " + count(stat.size(), "static splats")});
  }
  if (options.splat_lod && !stat.empty()) {
    const LodSummary lod = write_lod_set(dir / "splats_lod", stat, options.lod_options);
    std::string levels;
    for (size_t n : lod.counts) levels += (levels.empty() ? "" : " / ") + std::to_string(n);
    out.push_back({dir / "splats_lod", "SOG level-of-detail set, " + count(lod.counts.size(), "levels") + " (" + levels +
                                           " splats), " + count(lod.files, "files")});
  }
  if (options.sequence && !splats.objects.empty()) {
    const std::vector<SequenceFrame> frames = observed_frames(scene);
    const auto files = write_ply_sequence(dir / "splats_sequence", splats, frames, options.sh_degree,
                                          options.sequence_with_static);
    out.push_back({dir / "splats_sequence", "3DGS PLY sequence, " + count(files.size(), "frames") + " of " +
                                                (options.sequence_with_static ? "static + " : "") +
                                                count(splats.objects.size(), "moving objects")});
  }
  if (options.point_clouds) {
    write_point_cloud_ply(dir / "cloud_static.ply", {{&scene.static_cloud, -1, false, nullptr}}, "lfg4d static cloud");
    out.push_back({dir / "cloud_static.ply", "point cloud, " + count(scene.static_cloud.size(), "points")});
    if (!scene.predicted_cloud.empty()) {
      write_point_cloud_ply(dir / "cloud_predicted.ply", {{&scene.predicted_cloud, -1, true, nullptr}},
                            "lfg4d static cloud of the predicted frames");
      out.push_back({dir / "cloud_predicted.ply", "point cloud, " + count(scene.predicted_cloud.size(), "predicted points")});
    }
    std::vector<std::vector<int32_t>> instance_ids;
    const std::vector<CloudPart> parts = dynamic_parts(scene, instance_ids);
    if (!parts.empty()) {
      size_t points = 0;
      for (const auto& part : parts) points += part.points->size();
      write_point_cloud_ply(dir / "cloud_dynamic.ply", parts, "lfg4d moving points of every frame");
      out.push_back({dir / "cloud_dynamic.ply", "point cloud, " + count(points, "moving points")});
    }
  }
  if (options.glb && (!scene.static_cloud.empty() || !scene.cameras.empty())) {
    write_glb(dir / "scene.glb", scene, options.glb_options);
    out.push_back({dir / "scene.glb", "glTF binary, cloud and camera frustums"});
  }
  if (options.sky && !scene.sky.empty()) {
    write_png(dir / "sky.png", straight_alpha(scene.sky));
    out.push_back({dir / "sky.png", "sky map, equirectangular RGBA " + std::to_string(scene.sky.cols) + "x" +
                                        std::to_string(scene.sky.rows)});
  }
  if (options.tum && !scene.cameras.empty()) {
    const size_t observed = write_tum_trajectory(dir / "trajectory_observed.txt", scene, false);
    out.push_back({dir / "trajectory_observed.txt", "TUM trajectory, " + count(observed, "poses")});
    if (!cameras_per_frame(scene, true).empty()) {
      const size_t predicted = write_tum_trajectory(dir / "trajectory_predicted.txt", scene, true);
      out.push_back({dir / "trajectory_predicted.txt", "TUM trajectory, " + count(predicted, "predicted poses")});
    }
  }
  if (options.colmap && !cameras_per_frame(scene, false).empty()) {
    const ColmapSummary summary = write_colmap_model(dir / "colmap", scene, options.colmap_options);
    out.push_back({dir / "colmap", "COLMAP text model, " + count(summary.images, "images") + " (" +
                                       count(summary.images_written, "PNGs") + "), " + count(summary.points, "points")});
  }
  return out;
}

}  // namespace lfg::splat
