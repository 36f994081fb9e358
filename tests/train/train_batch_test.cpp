// Training batches: the targets a sample's teachers give reach the loss whatever else the sample has.
// Real video windows have the street teacher's classes and no geometry teacher; their semantics must
// still become the batch's semantic targets (they were dropped with the geometry once, so stage
// lfg-street-1 trained no video semantics).
#include <gtest/gtest.h>

#include "recon/semantics.h"
#include "recon/train/batch.h"

namespace lfg::train {
namespace {

constexpr int kW = 8, kH = 4;

// A photometric window of 2 observed + 1 future frames; every frame's class is `cls` where given.
TrainSample video_window(bool with_semantics, int cls) {
  TrainSample s;
  s.photometric = true;
  s.description = "video window";
  for (int i = 0; i < 3; ++i) {
    const cv::Mat rgb(kH, kW, CV_8UC3, cv::Scalar(10 * i, 20, 30));
    if (i < 2) s.student.push_back(rgb.clone());
    PredictedFrame f;
    f.image.assign(rgb.data, rgb.data + rgb.total() * 3);
    if (with_semantics) {
      f.semantics.assign(static_cast<size_t>(kW * kH * kNumClasses), 0.0f);
      for (int p = 0; p < kW * kH; ++p) f.semantics[static_cast<size_t>(p * kNumClasses + cls)] = 1.0f;
    }
    s.teacher.push_back(std::move(f));
  }
  return s;
}

TEST(TrainBatch, AVideoWindowsTeacherClassesAreItsSemanticTargets) {
  const Batch b = make_batch({video_window(true, 1), video_window(true, 5)});
  ASSERT_TRUE(b.targets.semantics.defined());
  EXPECT_FALSE(b.targets.local_points.defined()) << "no geometry teacher on real video";
  EXPECT_TRUE(b.targets.frames.defined());
  EXPECT_EQ(b.targets.semantics.sizes(), (std::vector<int64_t>{2, 3, kH, kW, kNumClasses}));
  // Sample 0 is all class 1, sample 1 all class 5, in every frame, the future one too.
  EXPECT_EQ(b.targets.semantics.argmax(-1)[0].min().item<int64_t>(), 1);
  EXPECT_EQ(b.targets.semantics.argmax(-1)[1].max().item<int64_t>(), 5);
}

TEST(TrainBatch, OneWindowWithoutClassesLeavesTheBatchWithoutSemanticTargets) {
  const Batch b = make_batch({video_window(true, 1), video_window(false, 0)});
  EXPECT_FALSE(b.targets.semantics.defined());
  EXPECT_TRUE(b.targets.frames.defined());
}

}  // namespace
}  // namespace lfg::train
