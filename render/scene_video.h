#pragma once
// A fused scene played over the clip's time along a camera path into an H.264 MP4: `lfg4d render
// --video` and the viewer's Export both make their videos here (docs/rendering.md, "Videos"). The
// static half is built once and the moving half at each frame's time, as the viewer draws them; with a
// level of detail the static splats are chosen per frame by distance (render/view_lod.h); the timeline
// can be burned in. Needs a current GL context (render/gl_context.h) on the calling thread.
#include <filesystem>
#include <functional>
#include <memory>

#include "recon/scene.h"
#include "recon/video_writer.h"
#include "render/camera_path.h"
#include "render/layer_options.h"
#include "splat/gaussian.h"

namespace lfg::render {

struct SceneVideoOptions {
  int width = 960, height = 540;  // even (yuv420p)
  double fps = 30;                // within (0, 240]
  double duration = 0;            // seconds of video, the clip's span stretched to it; 0: the clip's own
  CameraPath path;
  LayerOptions layers;  // automatic_layers(path.kind == Follow) is what `render` starts from
  // Static splats merged far from the camera where a merged voxel spans at most this many pixels; 0
  // draws every splat. Measured on the highway: 29 dB against every splat, a third of the time of 16 (36 dB).
  float lod_pixels = 32;
  bool timeline = true;           // "t = 3.20 s" and a bar of the clip's span, bottom left
  // The stretch of a longer video this scene draws (a long clip in parts, each drawing the frames in
  // its own time, pipeline/clip_parts.h): frames [first_frame, end_frame) of `frames` spread over the
  // timeline span t0..t1. frames 0: the scene's own span, stretched over `duration`, every frame.
  struct Stretch {
    double t0 = 0, t1 = 0;
    int frames = 0, first_frame = 0, end_frame = 0;
  } stretch;
};

struct SceneVideoResult {
  int frames = 0;
  size_t splats_per_frame = 0, points = 0;  // drawn, on average / the last frame's
  const char* encoder = "";                 // H264Writer::encoder_name
};

// The video a frame at a time, on the caller's GL context: the viewer makes one between its own
// frames this way (the GL functions are the process's, so a second context on a worker thread would
// swap them under the viewer). SCENE and GAUSSIANS must outlive it. Destroyed before commit(), it
// leaves nothing at OUT.
class SceneVideo {
 public:
  // Throws lfg::Error for bad options (naming them as `render`'s flags do), a scene without a timeline
  // and duration 0, and a frame size or an encoder that H264Writer refuses (naming OUT).
  SceneVideo(const Scene4D& scene, const splat::GaussianScene& gaussians, const SceneVideoOptions& options,
             const std::filesystem::path& out);
  // Its frames into WRITER, which the caller finishes and commits (a video of several scenes).
  SceneVideo(const Scene4D& scene, const splat::GaussianScene& gaussians, const SceneVideoOptions& options,
             H264Writer& writer);
  ~SceneVideo();
  SceneVideo(const SceneVideo&) = delete;
  SceneVideo& operator=(const SceneVideo&) = delete;

  int frames() const { return frames_; }
  int done() const { return done_; }
  bool finished() const { return done_ == frames_; }
  // Draws and encodes the next frame, and binds back the framebuffer, program, vertex array and
  // viewport that were bound; returns its timeline time.
  double render_next();
  // What was drawn so far.
  SceneVideoResult result() const;
  // After the last frame: checks that the file decodes to every frame and renames it to OUT (a video
  // with its own writer only).
  SceneVideoResult commit();

 private:
  struct State;
  void start(const Scene4D& scene, const SceneVideoOptions& options);
  std::unique_ptr<State> state_;
  int frames_ = 0, done_ = 0;
};

// The whole video in one call. ON_FRAME(done, total, t) runs after every frame; when it returns false
// the video stops unwritten and the result has frames = 0.
SceneVideoResult render_scene_video(const Scene4D& scene, const splat::GaussianScene& gaussians,
                                    const SceneVideoOptions& options, const std::filesystem::path& out,
                                    const std::function<bool(int, int, double)>& on_frame = {});

}  // namespace lfg::render
