#include "recon/fusion/filtered_frames.h"

#include <opencv2/core/utility.hpp>

#include "recon/error.h"

namespace lfg::fusion {

FilteredFrames::FilteredFrames(const Prediction& prediction, const FilterOptions& options)
    : prediction_(prediction),
      options_(options),
      keep_(prediction.frames.size()),
      counts_(prediction.frames.size()),
      done_(std::make_unique<std::once_flag[]>(prediction.frames.size())) {}

size_t FilteredFrames::index_of(const PredictedFrame& frame) const {
  const PredictedFrame* first = prediction_.frames.data();
  if (&frame < first || &frame >= first + prediction_.frames.size())
    throw Error("filtered frames: frame " + std::to_string(frame.frame_index) + " is not one of the prediction's");
  return static_cast<size_t>(&frame - first);
}

void FilteredFrames::filter_all(bool with_future) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < prediction_.frames.size(); ++i)
    if (with_future || !prediction_.frames[i].is_future) todo.push_back(i);
  cv::parallel_for_(cv::Range(0, static_cast<int>(todo.size())), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) ensure(todo[k]);
  });
}

void FilteredFrames::ensure(size_t i) {
  std::call_once(done_[i], [&] {
    filter_frame(prediction_.frames[i], prediction_.width, prediction_.height, options_, keep_[i], counts_[i]);
    ++filtered_;
  });
}

const std::vector<uint8_t>& FilteredFrames::keep(const PredictedFrame& frame) {
  const size_t i = index_of(frame);
  ++requests_;
  ensure(i);
  return keep_[i];
}

const FilterCounts& FilteredFrames::counts(const PredictedFrame& frame) {
  const size_t i = index_of(frame);
  ensure(i);
  return counts_[i];
}

}  // namespace lfg::fusion
