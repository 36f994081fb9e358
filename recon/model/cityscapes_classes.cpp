#include "recon/model/cityscapes_classes.h"

namespace lfg {

SemanticClass cityscapes_to_lfg(int train_id) {
  using C = SemanticClass;
  static constexpr std::array<C, kCityscapesClasses> kTable = {
      C::Road,       C::Background, C::Background,  C::Background, C::Background,  // road .. fence
      C::Background, C::TrafficLight, C::TrafficSign, C::Background, C::Background,  // pole .. terrain
      C::Sky,        C::Person,     C::Person,      C::Vehicle,    C::Vehicle,     // sky .. truck
      C::Vehicle,    C::Vehicle,    C::Vehicle,     C::Vehicle,    C::Background,  // bus .. ignore
  };
  return train_id >= 0 && train_id < kCityscapesClasses ? kTable[static_cast<size_t>(train_id)] : C::Background;
}

cv::Mat lfg_class_map(const float* logits, int width, int height) {
  cv::Mat map(height, width, CV_8U);
  const size_t plane = static_cast<size_t>(width) * height;
  for (size_t p = 0; p < plane; ++p) {
    int best = 0;
    for (int c = 1; c < kCityscapesClasses; ++c)
      if (logits[c * plane + p] > logits[best * plane + p]) best = c;
    map.data[p] = static_cast<uint8_t>(cityscapes_to_lfg(best));
  }
  return map;
}

}  // namespace lfg
