#include "app/segment_camvid.h"

#include <chrono>

#include "recon/datasets/camvid.h"
#include "recon/metrics/camvid_scores.h"
#include "recon/metrics/evaluate.h"

namespace lfg::app {

nlohmann::json validate_camvid_segmenter(const StreetSegmenter& segmenter, InputSize size,
                                         const std::filesystem::path& dir) {
  metrics::CamvidScorer scorer;
  double seconds = 0;
  for (const camvid::Run& run : camvid::load_split(dir, "val"))
    for (const camvid::Frame& f : run.frames) {
      const cv::Mat rgb = camvid::read_image(f.image);
      const auto start = std::chrono::steady_clock::now();
      const StreetSegmentation s = segmenter.segment(rgb, size);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      // The scorer reads a frame's argmax class: a one-hot of the class map is that class.
      PredictedFrame frame;
      frame.semantics.assign(static_cast<size_t>(rgb.total()) * kNumClasses, 0.0f);
      for (size_t p = 0; p < rgb.total(); ++p) frame.semantics[p * kNumClasses + s.classes.data[p]] = 1.0f;
      scorer.add(camvid::read_allowed(f.label), frame, rgb.cols, rgb.rows);
    }
  return {{"segmentation", metrics::segmentation_json(scorer.scores())},
          {"frames", scorer.frames()},
          {"dir", dir.string()},
          {"size", {size.width, size.height}},
          {"seconds", seconds}};
}

}  // namespace lfg::app
