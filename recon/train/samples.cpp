#include "recon/train/samples.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>

#include "recon/error.h"
#include "recon/prediction_io.h"
#include "recon/synth/world.h"
#include "recon/teach/teacher_files.h"
#include "recon/train/augment.h"
#include "recon/train/real_sources.h"

namespace lfg::train {
namespace fs = std::filesystem;
namespace {

cv::Mat image_of(const PredictedFrame& f, int width, int height) {
  return cv::Mat(height, width, CV_8UC3, const_cast<uint8_t*>(f.image.data())).clone();
}

std::vector<cv::Mat> student_frames(const std::vector<PredictedFrame>& teacher, int observed, int width, int height,
                                    const PhotometricParams* augment) {
  std::vector<cv::Mat> out;
  for (int i = 0; i < observed; ++i) {
    cv::Mat rgb = image_of(teacher[i], width, height);
    out.push_back(augment ? apply_photometric(rgb, *augment) : rgb);
  }
  return out;
}

class SynthSource : public SampleSource {
 public:
  explicit SynthSource(const TrainConfig& c) : c_(c) {}

  TrainSample train_sample(int step, int b) const override {
    const uint64_t k = static_cast<uint64_t>(step) * c_.batch + b;
    std::mt19937_64 rng(stream_seed(c_.seed, k));
    const double hz = c_.data.hz[rng() % c_.data.hz.size()];
    const int first = static_cast<int>(rng() % (c_.data.max_start_frame + 1));
    const PhotometricParams augment = draw_photometric(c_.augment, rng);
    return make(c_.data.train_seed + k, hz, first, &augment);
  }
  int validation_count() const override { return c_.data.validation_clips; }
  TrainSample validation_sample(int i) const override {
    const double hz = c_.data.hz[i % c_.data.hz.size()];
    return make(c_.data.validation_seed + i, hz, (i * 7) % (c_.data.max_start_frame + 1), nullptr);
  }

 private:
  TrainSample make(uint64_t seed, double hz, int first, const PhotometricParams* augment) const {
    TrainSample s;
    s.teacher = render_training_frames(seed, hz, first, c_.observed + c_.future, c_.input_width, c_.input_height,
                                       c_.data.render_threads, c_.data.vary_camera,
                                       c_.data.vary_light);
    s.student = student_frames(s.teacher, c_.observed, c_.input_width, c_.input_height, augment);
    s.min_confidence = 0.5;  // ground truth: 1 on geometry, 0 on sky
    s.description = "synthetic seed " + std::to_string(seed) + " at " + std::to_string(int(hz)) + " Hz from frame " +
                    std::to_string(first);
    return s;
  }
  const TrainConfig c_;  // a copy: the caller's config may be a temporary
};

// Nearest-neighbour resize of a per-pixel float map with `channels` values per pixel.
void resize_map(std::vector<float>& map, int channels, int w, int h, int new_w, int new_h) {
  if (map.empty() || (w == new_w && h == new_h)) return;
  cv::Mat src(h, w, CV_32FC(channels), map.data()), dst;
  cv::resize(src, dst, cv::Size(new_w, new_h), 0, 0, cv::INTER_NEAREST);
  map.assign(dst.ptr<float>(), dst.ptr<float>() + static_cast<size_t>(new_w) * new_h * channels);
}

class TeacherFileSource : public SampleSource {
 public:
  explicit TeacherFileSource(const TrainConfig& c) : c_(c) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(c.data.teacher_dir, ec))
      if (e.path().extension() == ".npz") files_.push_back(e.path());
    if (ec) throw file_error(c.data.teacher_dir.string(), "cannot list the teacher folder: " + ec.message());
    std::sort(files_.begin(), files_.end());
    const int held = std::max(0, c.data.validation_files);
    if (static_cast<int>(files_.size()) <= held)
      throw file_error(c.data.teacher_dir.string(), "holds " + std::to_string(files_.size()) +
                                                        " teacher .npz files; need more than the " +
                                                        std::to_string(held) + " held out for validation");
    validation_.assign(files_.end() - held, files_.end());
    files_.resize(files_.size() - held);
  }

  TrainSample train_sample(int step, int b) const override {
    std::mt19937_64 rng(stream_seed(c_.seed, static_cast<uint64_t>(step) * c_.batch + b));
    const fs::path& file = files_[rng() % files_.size()];
    const PhotometricParams augment = draw_photometric(c_.augment, rng);
    return make(file, &augment);
  }
  int validation_count() const override { return static_cast<int>(validation_.size()); }
  TrainSample validation_sample(int i) const override { return make(validation_[i], nullptr); }

 private:
  TrainSample make(const fs::path& file, const PhotometricParams* augment) const {
    Prediction p = load_prediction(file);
    const int frames = c_.observed + c_.future;
    std::vector<PredictedFrame> window;
    for (const PredictedFrame& f : p.frames)
      if (f.window == p.frames.front().window) window.push_back(f);
    if (static_cast<int>(window.size()) < frames)
      throw file_error(file.string(), "has " + std::to_string(window.size()) + " frames in its first window; training needs " +
                                          std::to_string(frames) + " (observed + future)");
    window.resize(frames);
    teach::check_teacher_finite(window, file.string());
    const int w = c_.input_width, h = c_.input_height;
    for (PredictedFrame& f : window) {
      if (f.image.empty()) throw file_error(file.string(), "has no images; the student needs the frames");
      if (f.local_points.empty() || f.confidence.empty())
        throw file_error(file.string(), "lacks local points or confidence");
      cv::Mat rgb = image_of(f, p.width, p.height);
      if (p.width != w || p.height != h) {
        cv::resize(rgb, rgb, cv::Size(w, h), 0, 0, cv::INTER_AREA);
        f.image.assign(rgb.data, rgb.data + static_cast<size_t>(w) * h * 3);
      }
      resize_map(f.local_points, 3, p.width, p.height, w, h);
      resize_map(f.confidence, 1, p.width, p.height, w, h);
      resize_map(f.semantics, kNumClasses, p.width, p.height, w, h);
      resize_map(f.motion, 1, p.width, p.height, w, h);
    }
    TrainSample s;
    s.teacher = std::move(window);
    s.student = student_frames(s.teacher, c_.observed, w, h, augment);
    s.min_confidence = c_.data.teacher_min_confidence;
    s.description = file.filename().string();
    return s;
  }
  const TrainConfig c_;  // a copy: the caller's config may be a temporary
  std::vector<fs::path> files_, validation_;
};

// Several sources by weight: one draw per step picks the source of the whole batch (the batch's
// tensors need one kind of sample). Validation takes every source's held-out samples.
class MixedSource : public SampleSource {
 public:
  MixedSource(uint64_t seed, std::vector<std::pair<double, std::unique_ptr<SampleSource>>> parts)
      : seed_(seed), parts_(std::move(parts)) {
    for (const auto& [weight, source] : parts_) total_ += weight;
  }
  TrainSample train_sample(int step, int b) const override {
    std::mt19937_64 rng(stream_seed(seed_ ^ 0x313Cu, static_cast<uint64_t>(step)));
    double u = std::uniform_real_distribution<double>(0.0, total_)(rng);
    for (const auto& [weight, source] : parts_) {
      if (u < weight) return source->train_sample(step, b);
      u -= weight;
    }
    return parts_.back().second->train_sample(step, b);  // u == total_ up to rounding
  }
  int validation_count() const override {
    int n = 0;
    for (const auto& part : parts_) n += part.second->validation_count();
    return n;
  }
  TrainSample validation_sample(int i) const override {
    for (const auto& part : parts_) {
      if (i < part.second->validation_count()) return part.second->validation_sample(i);
      i -= part.second->validation_count();
    }
    throw Error("validation sample index out of range");
  }

 private:
  uint64_t seed_;
  std::vector<std::pair<double, std::unique_ptr<SampleSource>>> parts_;
  double total_ = 0;
};

std::unique_ptr<SampleSource> make_base_source(const TrainConfig& config) {
  if (config.data.source == "teacher_files") return std::make_unique<TeacherFileSource>(config);
  return std::make_unique<SynthSource>(config);
}

}  // namespace

uint64_t stream_seed(uint64_t seed, uint64_t index) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::vector<PredictedFrame> render_training_frames(uint64_t seed, double hz, int first_frame, int frames, int width,
                                                   int height, int threads, bool vary_camera, bool vary_light) {
  SynthOptions o;
  o.seed = seed;
  o.hz = hz;
  o.frames = first_frame + frames;
  o.width = width;
  o.height = height;
  o.threads = threads;
  o.vary_camera = vary_camera;
  o.vary_light = vary_light;
  const SynthWorld world(o);
  std::vector<PredictedFrame> out;
  for (int i = 0; i < frames; ++i) out.push_back(world.render_frame(first_frame + i));
  return out;
}

std::unique_ptr<SampleSource> make_sample_source(const TrainConfig& config) {
  const DataConfig& d = config.data;
  if (d.mix_camvid <= 0 && d.mix_video <= 0) return make_base_source(config);
  std::vector<std::pair<double, std::unique_ptr<SampleSource>>> parts;
  if (d.mix_base > 0) parts.emplace_back(d.mix_base, make_base_source(config));
  if (d.mix_camvid > 0) parts.emplace_back(d.mix_camvid, make_camvid_source(config));
  if (d.mix_video > 0) parts.emplace_back(d.mix_video, make_video_source(config));
  return std::make_unique<MixedSource>(config.seed, std::move(parts));
}

}  // namespace lfg::train
