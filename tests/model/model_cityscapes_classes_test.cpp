// Cityscapes trainIds to LFG's 7 classes, exactly as the teacher README's table: a crafted logit
// tensor whose pixel p peaks at trainId p mod 20 must give that table's LFG class at every pixel.
#include <gtest/gtest.h>

#include <vector>

#include "recon/model/cityscapes_classes.h"

namespace lfg {
namespace {

using C = SemanticClass;

// The README's table, row by row (id: Cityscapes name -> LFG class).
const std::vector<C> kReadmeTable = {
    C::Road,          // 0 road
    C::Background,    // 1 sidewalk
    C::Background,    // 2 building
    C::Background,    // 3 wall
    C::Background,    // 4 fence
    C::Background,    // 5 pole
    C::TrafficLight,  // 6 traffic light
    C::TrafficSign,   // 7 traffic sign
    C::Background,    // 8 vegetation
    C::Background,    // 9 terrain
    C::Sky,           // 10 sky
    C::Person,        // 11 person
    C::Person,        // 12 rider
    C::Vehicle,       // 13 car
    C::Vehicle,       // 14 truck
    C::Vehicle,       // 15 bus
    C::Vehicle,       // 16 train
    C::Vehicle,       // 17 motorcycle
    C::Vehicle,       // 18 bicycle
    C::Background,    // 19 ignore
};

TEST(CityscapesClasses, CraftedLogitsMapToTheReadmeTable) {
  ASSERT_EQ(kReadmeTable.size(), static_cast<size_t>(kCityscapesClasses));
  const int width = 8, height = 5, plane = width * height;  // 40 pixels: every trainId twice
  std::vector<float> logits(static_cast<size_t>(kCityscapesClasses) * plane);
  for (int p = 0; p < plane; ++p)
    for (int c = 0; c < kCityscapesClasses; ++c)
      // Peak at p mod 20; the runner-up is the neighbouring id, so a mapping off by one would show.
      logits[c * plane + p] = c == p % kCityscapesClasses ? 3.0f : c == (p + 1) % kCityscapesClasses ? 2.5f : -1.0f - c;
  const cv::Mat map = lfg_class_map(logits.data(), width, height);
  ASSERT_EQ(map.type(), CV_8U);
  ASSERT_EQ(map.cols, width);
  ASSERT_EQ(map.rows, height);
  for (int p = 0; p < plane; ++p)
    EXPECT_EQ(map.data[p], static_cast<uint8_t>(kReadmeTable[p % kCityscapesClasses])) << "pixel " << p << ", trainId "
                                                                                         << p % kCityscapesClasses;
}

TEST(CityscapesClasses, TiesGoToTheLowerTrainIdAndUnknownIdsAreBackground) {
  std::vector<float> logits(kCityscapesClasses, 0.0f);
  logits[13] = 1.0f;  // car ...
  logits[19] = 1.0f;  // ... tied with ignore: the first wins
  EXPECT_EQ(lfg_class_map(logits.data(), 1, 1).data[0], static_cast<uint8_t>(C::Vehicle));
  EXPECT_EQ(cityscapes_to_lfg(-1), C::Background);
  EXPECT_EQ(cityscapes_to_lfg(20), C::Background);
  EXPECT_EQ(cityscapes_to_lfg(255), C::Background);  // Cityscapes' own ignore label
}

}  // namespace
}  // namespace lfg
