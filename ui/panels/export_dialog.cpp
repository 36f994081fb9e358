#include "ui/panels/export_dialog.h"

#include <imgui.h>

#include <array>
#include <chrono>

#include "recon/error.h"
#include "render/camera_path.h"

namespace lfg::ui {
namespace {

constexpr std::array<std::array<int, 2>, 4> kVideoSizes = {{{640, 360}, {960, 540}, {1280, 720}, {1920, 1080}}};
constexpr std::array<const char*, 4> kVideoSizeLabels = {"640x360", "960x540", "1280x720", "1920x1080"};
constexpr std::array<int, 4> kVideoRates = {10, 25, 30, 60};
constexpr std::array<const char*, 4> kVideoRateLabels = {"10 fps", "25 fps", "30 fps", "60 fps"};

}  // namespace

ExportDialog::ExportDialog(const std::filesystem::path& folder) : folder_(folder.string()) {
  options_.sequence = false;  // the slowest export; one click away in the dialog
}

void ExportDialog::advance_video(PanelContext& context) {
  if (!video_job_) return;
  try {
    // About 30 ms of frames, at least one, so the viewer stays responsive while it works.
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(30);
    do video_job_->render_next();
    while (!video_job_->finished() && std::chrono::steady_clock::now() < until);
    if (video_job_->finished()) {
      const render::SceneVideoResult r = video_job_->commit();
      video_written_ = video_path_.filename().string() + ": H.264 video, " + std::to_string(r.frames) + " frames " +
                       video_format_ + ", follow camera (by " + r.encoder + ")";
      video_job_.reset();
      video_scene_.reset();
    }
  } catch (const Error& e) {
    context.error = e.what();
    video_job_.reset();
    video_scene_.reset();
  }
  context.state.exporting_video = video_job_ != nullptr;
}

void ExportDialog::draw(PanelContext& context) {
  advance_video(context);
  if (!context.state.show_export) return;
  ImGui::SetNextWindowPos(ImVec2(context.slot(Dock::Center).x + 40, 80), ImGuiCond_Appearing);
  ImGui::Begin(name(), &context.state.show_export, ImGuiWindowFlags_AlwaysAutoResize);
  char buffer[1024];
  std::snprintf(buffer, sizeof buffer, "%s", folder_.c_str());
  ImGui::SetNextItemWidth(320);
  if (ImGui::InputText("folder", buffer, sizeof buffer)) folder_ = buffer;
  std::error_code ec;  // where that is, so a relative folder is no surprise
  const std::filesystem::path where = std::filesystem::absolute(folder_, ec).lexically_normal();
  ImGui::TextDisabled("= %s", ec ? folder_.c_str() : where.c_str());
  context.remember_item("export folder");
  auto& o = options_;
  // The static splats' formats are the table --format reads (splat/export_all.h), on one row by the
  // names --format takes (the file each writes in its tooltip), so the dialog stays short.
  ImGui::TextUnformatted("static splats:");
  for (const splat::SplatFormat& f : splat::splat_formats()) {
    ImGui::SameLine();
    ImGui::Checkbox(f.name, &(o.*f.enabled));
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", f.label);
    context.remember_item(f.name);
  }
  const std::pair<const char*, bool*> others[] = {{"PLY sequence of moving splats (splats_sequence/)", &o.sequence},
                                                  {"point-cloud PLY (cloud_*.ply)", &o.point_clouds},
                                                  {"GLB with frustums (scene.glb)", &o.glb},
                                                  {"TUM trajectories (trajectory_*.txt)", &o.tum},
                                                  {"COLMAP text model (colmap/)", &o.colmap},
                                                  {"sky map (sky.png)", &o.sky}};
  for (const auto& [label, enabled] : others) {
    ImGui::Checkbox(label, enabled);
    context.remember_item(label);
  }
  ImGui::SliderInt("SH degree", &o.sh_degree, 0, 3);
  ImGui::Checkbox("follow-camera video (follow.mp4)", &video_);
  context.remember_item("follow-camera video");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("the scene over the clip's time from behind the ego car, as lfg4d render --video draws it");
  if (video_) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(100);
    ImGui::Combo("##video size", &video_size_, kVideoSizeLabels.data(), static_cast<int>(kVideoSizeLabels.size()));
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    ImGui::Combo("##video rate", &video_fps_, kVideoRateLabels.data(), static_cast<int>(kVideoRateLabels.size()));
  }
  const bool can = context.scene && !context.export_job.running() && !video_job_;
  if (!can) ImGui::BeginDisabled();
  const bool export_clicked = ImGui::Button("Export");
  context.remember_item("Export");
  if (export_clicked) {
    context.export_job.start(
        [scene = context.scene, dir = std::filesystem::path(folder_), options = o](Progress& progress) {
          pipeline::Options run;
          run.exports = options;
          run.scene_dir = dir;
          // The shown scene and its splats are lent to the run: the job holds them alive.
          pipeline::Input input = pipeline::Input::fused(std::shared_ptr<const Scene4D>(scene, &scene->scene),
                                                         scene->source,
                                                         std::shared_ptr<const splat::GaussianScene>(scene, &scene->splats));
          pipeline::Callbacks callbacks;
          callbacks.progress = &progress;
          return pipeline::run(std::move(input), run, {}, callbacks).exports;
        },
        folder_);
    if (video_) {
      try {
        std::filesystem::create_directories(folder_);
        render::SceneVideoOptions v;
        v.width = kVideoSizes[video_size_][0];
        v.height = kVideoSizes[video_size_][1];
        v.fps = kVideoRates[video_fps_];
        v.path = render::parse_camera_path("follow", context.scene->scene);
        // What the view shows (colouring, classes, filters, sky), seen as the follow camera sees.
        v.layers = render::automatic_layers(true, context.state.layers);
        video_path_ = std::filesystem::path(folder_) / "follow.mp4";
        video_scene_ = context.scene;
        video_job_ = std::make_unique<render::SceneVideo>(video_scene_->scene, video_scene_->splats, v, video_path_);
        video_written_.clear();
        video_format_ = std::string("at ") + kVideoRateLabels[video_fps_] + ", " + kVideoSizeLabels[video_size_];
        context.state.exporting_video = true;
      } catch (const std::exception& e) {
        context.error = e.what();
      }
    }
  }
  if (!can) ImGui::EndDisabled();
  if (context.export_job.running()) {
    ImGui::SameLine();
    ImGui::TextUnformatted("exporting...");
  }
  if (video_job_) {
    ImGui::ProgressBar(static_cast<float>(video_job_->done()) / static_cast<float>(video_job_->frames()), ImVec2(200, 0));
    ImGui::SameLine();
    ImGui::Text("video: %d of %d frames", video_job_->done(), video_job_->frames());
    ImGui::SameLine();
    if (ImGui::Button("Cancel video")) {  // the writer leaves nothing behind
      video_job_.reset();
      video_scene_.reset();
      context.state.exporting_video = false;
    }
    context.remember_item("Cancel video");
  }
  for (const auto& f : context.exported)
    ImGui::BulletText("%s: %s", f.path.filename().string().c_str(), f.description.c_str());
  if (!video_written_.empty()) ImGui::BulletText("%s", video_written_.c_str());
  ImGui::End();
}

}  // namespace lfg::ui
