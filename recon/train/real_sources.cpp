#include "recon/train/real_sources.h"

#include <algorithm>
#include <mutex>
#include <opencv2/core.hpp>
#include <random>

#include "recon/clip.h"
#include "recon/datasets/camvid.h"
#include "recon/error.h"
#include "recon/model/street_segmenter.h"
#include "recon/network_view.h"
#include "recon/train/augment.h"
#include "recon/train/window_view.h"

namespace lfg::train {
namespace {

PredictedFrame image_frame(const cv::Mat& rgb) {
  PredictedFrame f;
  const cv::Mat c = rgb.isContinuous() ? rgb : rgb.clone();
  f.image.assign(c.data, c.data + c.total() * 3);
  return f;
}

std::vector<cv::Mat> student_of(const std::vector<cv::Mat>& rgb, int observed, const PhotometricParams* augment) {
  std::vector<cv::Mat> out;
  for (int i = 0; i < observed; ++i) out.push_back(augment ? apply_photometric(rgb[i], *augment) : rgb[i].clone());
  return out;
}

class CamvidSource : public SampleSource {
 public:
  explicit CamvidSource(const TrainConfig& c) : c_(c) {
    train_ = windows_of(camvid::load_split(c.data.camvid_dir, "train"));
    const std::vector<Window> val = windows_of(camvid::load_split(c.data.camvid_dir, "val"));
    if (train_.empty())
      throw file_error(c.data.camvid_dir.string(), "has no run of " + std::to_string(c.observed) + " labelled train frames");
    // Validation windows spread evenly over the val split.
    const int k = std::min<int>(c.data.camvid_validation_windows, static_cast<int>(val.size()));
    for (int i = 0; i < k; ++i) validation_.push_back(val[static_cast<size_t>(i) * val.size() / k]);
  }

  TrainSample train_sample(int step, int b) const override {
    std::mt19937_64 rng(stream_seed(c_.seed ^ 0xCA3u, static_cast<uint64_t>(step) * c_.batch + b));
    const Window& w = train_[rng() % train_.size()];
    const WindowView view = random_window_view(camvid::kWidth, camvid::kHeight, c_.input_width, c_.input_height, {}, rng);
    const PhotometricParams augment = draw_photometric(c_.augment, rng);
    return make(w, view, &augment);
  }
  int validation_count() const override { return static_cast<int>(validation_.size()); }
  TrainSample validation_sample(int i) const override {
    return make(validation_[i], centre_window_view(camvid::kWidth, camvid::kHeight, c_.input_width, c_.input_height), nullptr);
  }

 private:
  struct Window {
    std::vector<camvid::Frame> frames;  // observed, then the labelled future frames the run has
  };

  std::vector<Window> windows_of(const std::vector<camvid::Run>& runs) const {
    std::vector<Window> out;
    const size_t frames = static_cast<size_t>(c_.observed + c_.future);
    for (const camvid::Run& run : runs)
      for (size_t s = 0; s + c_.observed <= run.frames.size(); ++s) {
        Window w;
        for (size_t i = s; i < std::min(run.frames.size(), s + frames); ++i) w.frames.push_back(run.frames[i]);
        out.push_back(std::move(w));
      }
    return out;
  }

  TrainSample make(const Window& w, const WindowView& view, const PhotometricParams* augment) const {
    TrainSample s;
    std::vector<cv::Mat> rgb;
    for (const camvid::Frame& f : w.frames) {
      rgb.push_back(view_image(view, camvid::read_image(f.image)));
      s.allowed.push_back(view_labels(view, camvid::read_allowed(f.label)));
    }
    for (const cv::Mat& m : rgb) s.teacher.push_back(image_frame(m));
    // Future frames past the end of the run: the last image (never shown to the student), no label.
    while (static_cast<int>(s.teacher.size()) < c_.observed + c_.future) {
      s.teacher.push_back(image_frame(rgb.back()));
      s.allowed.emplace_back();
    }
    s.student = student_of(rgb, c_.observed, augment);
    s.description = "CamVid " + w.frames.front().image.filename().string();
    return s;
  }

  const TrainConfig c_;
  std::vector<Window> train_, validation_;
};

class VideoSource : public SampleSource {
 public:
  explicit VideoSource(const TrainConfig& c) : c_(c) {
    const int span = (c.observed + c.future - 1) * c.data.video_max_stride + 1;
    for (const auto& path : c.data.videos) {
      Video v;
      v.name = path.filename().string();
      Clip clip = load_clip(path);
      v.frames = std::move(clip.frames);
      v.camera = clip.intrinsics;
      const int held = static_cast<int>(v.frames.size() * c.data.video_validation_fraction);
      v.train_end = static_cast<int>(v.frames.size()) - held;
      if (v.train_end < span)
        throw file_error(path.string(), "has " + std::to_string(v.train_end) + " training frames; a window at stride " +
                                            std::to_string(c.data.video_max_stride) + " spans " + std::to_string(span));
      videos_.push_back(std::move(v));
    }
    if (!c.data.video_teacher.empty())
      teacher_ = std::make_unique<StreetSegmenter>(StreetSegmenter::load(c.data.video_teacher));
    const int frames = c.observed + c.future, stride = std::min(2, c.data.video_max_stride);
    for (size_t v = 0; v < videos_.size(); ++v) {
      const int last_start = static_cast<int>(videos_[v].frames.size()) - (frames - 1) * stride - 1;
      for (int i = 0; i < c.data.video_validation_windows && last_start >= videos_[v].train_end; ++i)
        validation_.push_back({v, videos_[v].train_end + (last_start - videos_[v].train_end) * i /
                                                              std::max(1, c.data.video_validation_windows - 1),
                               stride});
    }
  }

  TrainSample train_sample(int step, int b) const override {
    std::mt19937_64 rng(stream_seed(c_.seed ^ 0x51DEu, static_cast<uint64_t>(step) * c_.batch + b));
    const size_t v = rng() % videos_.size();
    const int stride = 1 + static_cast<int>(rng() % c_.data.video_max_stride);
    const int span = (c_.observed + c_.future - 1) * stride + 1;
    const int start = static_cast<int>(rng() % (videos_[v].train_end - span + 1));
    const cv::Mat& first = videos_[v].frames.front();
    const WindowView view = random_window_view(first.cols, first.rows, c_.input_width, c_.input_height, videos_[v].camera, rng);
    const PhotometricParams augment = draw_photometric(c_.augment, rng);
    return make({v, start, stride}, view, &augment);
  }
  int validation_count() const override { return static_cast<int>(validation_.size()); }
  TrainSample validation_sample(int i) const override {
    const cv::Mat& first = videos_[validation_[i].video].frames.front();
    return make(validation_[i], centre_window_view(first.cols, first.rows, c_.input_width, c_.input_height), nullptr);
  }

 private:
  struct Video {
    std::string name;
    std::vector<cv::Mat> frames;
    Intrinsics camera;  // in source pixels, when the clip states it (a calib.txt beside its frames)
    int train_end = 0;  // frames [0, train_end) train; the rest validate
  };
  struct Window {
    size_t video = 0;
    int start = 0, stride = 1;
  };

  TrainSample make(const Window& w, const WindowView& view, const PhotometricParams* augment) const {
    TrainSample s;
    std::vector<cv::Mat> rgb;
    for (int i = 0; i < c_.observed + c_.future; ++i)
      rgb.push_back(view_image(view, videos_[w.video].frames[w.start + i * w.stride]));
    for (const cv::Mat& m : rgb) s.teacher.push_back(image_frame(m));
    if (teacher_) {  // the street teacher's classes of what each frame shows, as the student sees it
      const std::lock_guard<std::mutex> lock(teacher_mutex_);
      for (size_t i = 0; i < rgb.size(); ++i) s.teacher[i].semantics = teacher_->probabilities(rgb[i], rgb[i].cols, rgb[i].rows);
    }
    s.student = student_of(rgb, c_.observed, augment);
    s.photometric = true;
    if (videos_[w.video].camera.valid()) s.focal = view.view.to_network(videos_[w.video].camera).fx;
    s.description = videos_[w.video].name + " from frame " + std::to_string(w.start) + " every " +
                    std::to_string(w.stride);
    return s;
  }

  const TrainConfig c_;
  std::vector<Video> videos_;
  std::vector<Window> validation_;
  std::unique_ptr<StreetSegmenter> teacher_;
  mutable std::mutex teacher_mutex_;  // one forward at a time: the segmenter keeps its buffers
};

}  // namespace

std::unique_ptr<SampleSource> make_camvid_source(const TrainConfig& config) {
  return std::make_unique<CamvidSource>(config);
}
std::unique_ptr<SampleSource> make_video_source(const TrainConfig& config) {
  return std::make_unique<VideoSource>(config);
}

}  // namespace lfg::train
