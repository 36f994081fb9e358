#include "recon/fusion/clip_colours.h"

#include <cmath>
#include <map>

#include "recon/error.h"
#include "recon/network_view.h"

namespace lfg::fusion {

int attach_clip_images(Prediction& p, const Clip& clip) {
  std::map<int, size_t> by_index;
  for (size_t k = 0; k < clip.size(); ++k) by_index.emplace(clip.frame_index[k], k);
  const double tolerance = 0.5 * clip.sample_interval();
  NetworkView view;
  try {
    view = prediction_network_view(p, clip.width(), clip.height());
  } catch (const Error& e) {
    throw file_error(clip.source, e.what());
  }
  int missing = 0;
  for (auto& f : p.frames) {
    if (!f.image.empty()) continue;
    long k = -1;
    if (auto it = by_index.find(f.frame_index); it != by_index.end()) {
      k = static_cast<long>(it->second);
    } else {
      double best = tolerance;
      for (size_t j = 0; j < clip.size(); ++j)
        if (std::abs(clip.time[j] - f.time) <= best) {
          best = std::abs(clip.time[j] - f.time);
          k = static_cast<long>(j);
        }
    }
    if (k < 0) {
      ++missing;
      continue;
    }
    cv::Mat rgb = view.apply(clip.frames[k]);
    if (!rgb.isContinuous()) rgb = rgb.clone();
    f.image.assign(rgb.data, rgb.data + p.pixels() * 3);
  }
  return missing;
}

}  // namespace lfg::fusion
