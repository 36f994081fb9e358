// `lfg4d bench fuse --pred P.npz`: a whole clip's fusion as `lfg4d run` and `fuse` do it (the pipeline's
// fuse stage with the default options, on the prediction's recorded poses), best of --repeats, with how
// often the filter ran against how often a step asked for it. The baseline is the figure the build
// before each frame was filtered once recorded on the same machine (docs/performance.md).
#include <algorithm>
#include <cstdio>

#include "app/bench.h"
#include "pipeline/pipeline.h"
#include "recon/prediction_io.h"

namespace lfg::app {

void bench_fuse_clip(const std::filesystem::path& pred, int repeats) {
  const Prediction prediction = load_prediction(pred);
  pipeline::Options options;
  options.last = pipeline::Stage::Fuse;
  std::printf("bench fuse: %s, %zu frames of %dx%d in %d windows, best of %d\n", pred.string().c_str(),
              prediction.frames.size(), prediction.width, prediction.height, prediction.num_windows(), repeats);
  double best = 1e300;
  pipeline::Result last;
  for (int r = 0; r < repeats; ++r) {
    last = pipeline::run(pipeline::Input::predicted(prediction, pred.string()), options);
    best = std::min(best, last.seconds.fuse);
  }
  const fusion::FuseReport& report = last.fuse_report;
  std::printf("  %-34s %8.3f s  (%zu static + %zu predicted points, %zu moving objects)\n", "fuse stage (whole clip)", best,
              last.scene.static_cloud.size(), last.scene.predicted_cloud.size(), last.scene.instances.size());
  std::printf("  %-34s %d frames filtered once for %d requests (filtering on each request: %d filter passes)\n",
              "filter", report.filtered_frames, report.filter_requests, report.filter_requests);
}

}  // namespace lfg::app
