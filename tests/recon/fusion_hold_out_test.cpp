// Held-out frames (FuseOptions::hold_out_every) on the synthetic world's ground truth: the scene keeps
// their cameras and images and marks them, and its clouds are exactly those of the same clip fused
// without them.
#include <gtest/gtest.h>

#include <set>

#include "recon/error.h"
#include "recon/fusion/fuse.h"
#include "recon/synth/world.h"

namespace lfg::fusion {
namespace {

Prediction truth() {
  SynthOptions o;
  o.seed = 5;
  o.frames = 9;
  o.width = 154;
  o.height = 84;
  return render_synthetic_clip(o).gt;
}

TEST(FusionHoldOut, HeldOutFramesKeepTheirCamerasAndAddNothingToTheClouds) {
  const Prediction all = truth();
  FuseOptions options;
  options.voxel_size = 0.1f;  // fixed: the median depth of fewer frames would change it
  options.hold_out_every = 3;
  FuseReport report;
  const Scene4D held = fuse_prediction(all, options, &report);

  Prediction without = all;
  without.frames.clear();
  for (size_t k = 0; k < all.frames.size(); ++k)
    if (k % 3 != 2) without.frames.push_back(all.frames[k]);
  options.hold_out_every = 0;
  const Scene4D reference = fuse_prediction(without, options);

  EXPECT_EQ(report.held_out_frames, 3);
  ASSERT_EQ(held.cameras.size(), all.frames.size());
  std::set<int> held_out;
  for (const auto& c : held.cameras) {
    if (c.held_out) held_out.insert(c.frame_index);
    EXPECT_FALSE(c.image.empty()) << "frame " << c.frame_index << " keeps its image to be scored against";
  }
  EXPECT_EQ(held_out, (std::set<int>{2, 5, 8}));
  ASSERT_EQ(held.static_cloud.size(), reference.static_cloud.size());
  for (size_t i = 0; i < held.static_cloud.size(); ++i) {
    ASSERT_EQ(held.static_cloud.position[i], reference.static_cloud.position[i]) << "point " << i;
    ASSERT_EQ(held.static_cloud.color[i], reference.static_cloud.color[i]) << "point " << i;
  }
  ASSERT_EQ(held.dynamic_frames.size(), reference.dynamic_frames.size());
  for (const auto& d : held.dynamic_frames) EXPECT_EQ(held_out.count(d.frame_index), 0u) << "frame " << d.frame_index;
  EXPECT_GT(held.dynamic_frames.size(), 0u) << "the clip has moving things to leave out";
}

TEST(FusionHoldOut, EveryFrameCannotBeHeldOut) {
  FuseOptions options;
  options.hold_out_every = 1;
  EXPECT_THROW(fuse_prediction(truth(), options), Error);
  options.hold_out_every = -2;
  EXPECT_THROW(fuse_prediction(truth(), options), Error);
}

// Issue 32: --hold-out above the frame count held nothing out without a word, and eval --photometric
// then gave the consistency score in place of the held-out one.
TEST(FusionHoldOut, MoreThanTheObservedFramesIsRefused) {
  FuseOptions options;
  options.hold_out_every = 10;  // the clip has 9
  try {
    fuse_prediction(truth(), options);
    FAIL() << "held out none of the frames without a word";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("holds out none of the 9 observed frames"), std::string::npos) << e.what();
  }
  options.hold_out_every = 9;  // the last frame
  FuseReport report;
  fuse_prediction(truth(), options, &report);
  EXPECT_EQ(report.held_out_frames, 1);
}

}  // namespace
}  // namespace lfg::fusion
