// `lfg4d view [INPUT]`: the interactive viewer, or with --screenshot an offscreen render of its window
// for automation (timed: it prints frames per second).
#include <memory>

#include "app/clip_flags.h"
#include "app/commands.h"
#include "app/depth_flags.h"
#include "app/fusion_flags.h"
#include "app/model_flags.h"
#include "app/number_checks.h"
#include "app/semantics_flags.h"
#include "pipeline/cache_location.h"
#include "recon/error.h"
#include "recon/model/lazy_loaded.h"
#include "recon/model/predictor.h"
#include "ui/viewer_app.h"
#include "ui/viewer_settings.h"

namespace lfg::app {
namespace {

struct ViewOptions {
  std::string input, screenshot, size = "1280x800", gl = "auto";
  int frames = 3;
  double time = -1;
  ModelFlags model;
  SemanticsFlags semantics;
  DepthFlags depth;
  ClipFlags clip{10};
  FuseCommandOptions fuse;
};

void run_view(const ViewOptions& o) {
  ui::ViewerRun run;
  run.input = o.input;
  run.screenshot = o.screenshot;
  run.frames = o.frames;
  const Size size = parse_size(o.size, "--window-size");
  run.width = size.width;
  run.height = size.height;
  run.time = o.time;
  run.context = render::parse_context_kind(o.gl);
  // The weights load when a clip is first opened (a scene folder needs none), then stay.
  auto model = std::make_shared<LazyLoaded<Predictor>>(model_path(o.model));
  run.load.models = {[model]() -> WindowPredictor& { return model->get(); }, o.semantics.loader()};
  run.load.cache_root = pipeline::default_predict_cache_root();
  run.load.pipeline = to_pipeline_options(o.fuse, {});
  run.load.pipeline.decode = o.clip.clip_options();
  run.load.pipeline.predict = to_predict_options(o.model);
  run.load.pipeline.predict.aspect = o.clip.aspect_mode();
  run.load.pipeline.semantics = o.semantics.semantics();
  run.load.pipeline.depth = o.depth.depth();
  if (o.screenshot.empty()) run.settings_file = ui::default_settings_file();  // automation reads none
  const ui::ViewerRunReport report = ui::run_viewer(run);
  if (!o.screenshot.empty())
    std::printf("view: %d frames at %dx%d in %.3f s (%.3f s CPU) = %.1f fps on %s (%zu points, %zu splats drawn); "
                "wrote %s\n",
                report.frames, run.width, run.height, report.seconds, report.cpu_seconds, report.fps(),
                report.context.c_str(), report.points, report.splats, o.screenshot.c_str());
}

}  // namespace

void add_view(CLI::App& root) {
  auto* cmd = root.add_subcommand("view", "Open the interactive 4D viewer on a clip, a scene folder or a prediction");
  auto o = std::make_shared<ViewOptions>();
  cmd->add_option("input", o->input, "Clip (video or folder of frames), scene folder or prediction .npz");
  cmd->add_option("--screenshot", o->screenshot, "Render --frames frames, write the last one here (PNG) and quit");
  cmd->add_option("--frames", o->frames, "Frames to render for --screenshot")->capture_default_str()->check(positive_number());
  cmd->add_option("--window-size", o->size, "Window size WxH")->capture_default_str();
  cmd->add_option("--time", o->time, "Start with the cursor at this time (seconds)");
  cmd->add_option("--gl", o->gl, "GL context: auto (a window when there is a display), window, osmesa, egl")
      ->capture_default_str();
  ModelFlagSet model_flags;
  model_flags.size = false;  // the network runs at the checkpoint's size
  model_flags.model_help = "Weights for clips (.safetensors; default: the bundled model)";
  add_model_flags(*cmd, o->model, model_flags);
  add_semantics_flags(*cmd, o->semantics);
  add_depth_flag(*cmd, o->depth);
  add_model_clip_flags(*cmd, o->clip);
  add_fusion_options(*cmd, o->fuse);  // the same fusion as `lfg4d fuse` and `lfg4d run`
  cmd->callback([o] { run_view(*o); });
}

}  // namespace lfg::app
