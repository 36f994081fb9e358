// `lfg4d view [INPUT]`: the interactive viewer, or with --screenshot an offscreen render of its window
// for automation (timed: it prints frames per second).
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <functional>
#include <iomanip>
#include <memory>
#include <sstream>

#include "app/commands.h"
#include "recon/bundled_model.h"
#include "recon/clip.h"
#include "recon/error.h"
#include "recon/model/predictor.h"
#include "ui/viewer_app.h"

namespace lfg::app {
namespace {
namespace fs = std::filesystem;

struct ViewOptions {
  std::string input, screenshot, size = "1280x800", gl = "auto", model;
  int frames = 3;
  double time = -1;
  double hz = 10;
};

// Per-clip folder of finished windows: the predictor reuses it when the weights and options match, so
// reopening a clip does not run the model again.
fs::path predict_cache_dir(const fs::path& clip) {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const fs::path root = xdg && *xdg ? fs::path(xdg) : home && *home ? fs::path(home) / ".cache" : fs::temp_directory_path();
  std::error_code ec;
  const fs::path absolute = fs::weakly_canonical(clip, ec);
  std::ostringstream name;
  name << clip.stem().string() << "-" << std::hex << std::setw(16) << std::setfill('0')
       << std::hash<std::string>{}(absolute.string());
  return root / "lfg4d" / "predict" / name.str();
}

ui::PredictClip make_predictor(const ViewOptions& o) {
  const fs::path model = o.model.empty() ? bundled_model_path() : fs::path(o.model);
  const double hz = o.hz;
  return [model, hz](const fs::path& path, ui::Progress& progress) {
    progress.set(0.01, "loading the model");
    Predictor predictor = Predictor::load(model);
    progress.set(0.03, "reading the clip");
    ClipOptions clip_options;
    clip_options.hz = hz;
    const Clip clip = load_clip(path, clip_options);
    PredictOptions options;
    options.cache_dir = predict_cache_dir(path);
    PredictStats stats;
    std::atomic<bool> cancel{false};
    Prediction prediction = predictor.predict(
        clip, options,
        [&](int done, int total) {
          progress.set(0.05 + 0.7 * done / std::max(1, total),
                       "window " + std::to_string(done) + " of " + std::to_string(total));
          if (progress.cancelled()) cancel = true;
        },
        &cancel, &stats);
    if (stats.cancelled || progress.cancelled()) throw ui::Cancelled();
    spdlog::info("view: {} windows ({} from the cache at {})", stats.windows, stats.reused, options.cache_dir.string());
    return prediction;
  };
}

void run_view(const ViewOptions& o) {
  ui::ViewerRun run;
  run.input = o.input;
  run.screenshot = o.screenshot;
  run.frames = o.frames;
  const Size size = parse_size(o.size);
  run.width = size.width;
  run.height = size.height;
  run.time = o.time;
  run.context = render::parse_context_kind(o.gl);
  run.predict = make_predictor(o);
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
  cmd->add_option("--frames", o->frames, "Frames to render for --screenshot")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--size", o->size, "Window size WxH")->capture_default_str();
  cmd->add_option("--time", o->time, "Start with the cursor at this time (seconds)");
  cmd->add_option("--gl", o->gl, "GL context: auto (a window when there is a display), window, osmesa, egl")
      ->capture_default_str();
  cmd->add_option("--model", o->model, "Weights for clips (.safetensors; default: the bundled model)");
  cmd->add_option("--hz", o->hz, "Sampling rate for clips")->capture_default_str();
  cmd->callback([o] { run_view(*o); });
}

}  // namespace lfg::app
