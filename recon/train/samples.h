#pragma once
// Training clips: what the student sees (its first N frames, augmented) and what the teachers say
// about all N + M frames. Two base sources: the synthetic world, whose exact ground truth plays the
// teachers (pi3 for geometry and pose, SegFormer for semantics, the motion pseudo-labels), and a
// folder of teacher predictions (.npz as `lfg4d predict` writes them, e.g. pi3 run on all N + M
// frames), optionally with semantic and motion labels. Every sample is a pure function of the
// config and its index, so a resumed run sees exactly the data an uninterrupted one would. Real
// CamVid labels and real video mix in by weight (real_sources.h, DataConfig::mix_*).
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "recon/prediction.h"
#include "recon/train/train_config.h"

namespace lfg::train {

struct TrainSample {
  std::vector<cv::Mat> student;  // N RGB8 frames at the input size (augmented for training)
  // N + M frames at the input size with their images: local_points, cam_to_world and confidence
  // from geometry teachers (none on real video or CamVid: then every frame's maps are empty);
  // semantics and motion when the teachers give them. Geometry counts where confidence > min_confidence.
  std::vector<PredictedFrame> teacher;
  // Partial semantic labels: one CV_8U allowed-class mask per frame (recon/datasets/camvid.h), an
  // empty Mat for a frame without labels; an empty vector when the sample has none.
  std::vector<cv::Mat> allowed;
  bool photometric = false;  // real video: the photometric loss rebuilds teacher[].image
  // The camera's focal length in pixels of the input size, when the clip states it (real video with a
  // calib.txt); 0 otherwise. The photometric and rays terms take it over the one the student implies.
  double focal = 0;
  double min_confidence = 0.5;
  std::string description;  // "synthetic seed 17 at 5 Hz from frame 3", or the file name
};

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  // Sample b of the batch of `step` (fresh data every step).
  virtual TrainSample train_sample(int step, int b) const = 0;
  virtual int validation_count() const = 0;
  // Held-out clip i, never augmented.
  virtual TrainSample validation_sample(int i) const = 0;
};

// An independent random stream seed for item `index` of the run seeded `seed` (splitmix64).
uint64_t stream_seed(uint64_t seed, uint64_t index);

// Throws lfg::Error naming the teacher folder when it holds no usable file.
std::unique_ptr<SampleSource> make_sample_source(const TrainConfig& config);

// The synthetic clip the trainer would use: seed, rate and first frame as given (also what the
// validation of `lfg4d eval` renders). Frames at width x height; vary_camera and vary_light as in SynthOptions.
std::vector<PredictedFrame> render_training_frames(uint64_t seed, double hz, int first_frame, int frames, int width,
                                                   int height, int threads, bool vary_camera = false,
                                                   bool vary_light = false);

}  // namespace lfg::train
