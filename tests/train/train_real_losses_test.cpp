// The losses of real data on hand-made cases with known answers: the partial-label cross-entropy
// (CamVid's sign-or-light), motion from labels of classes that cannot move, and the photometric
// reprojection and depth-consistency losses (real video), and the pinhole rays of frames without a
// geometry teacher.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "recon/train/losses.h"
#include "recon/train/photometric_loss.h"
#include "recon/train/pinhole_loss.h"

namespace lfg::train {
namespace {

using torch::indexing::Slice;

constexpr int kLight = 3, kSign = 4, kRoad = 0, kVehicle = 1, kSky = 5;

// One frame of three pixels: [1,1,1,3,7].
torch::Tensor one_frame(const std::vector<std::vector<float>>& pixels) {
  std::vector<torch::Tensor> rows;
  for (const auto& p : pixels) rows.push_back(torch::tensor(p));
  return torch::stack(rows).view({1, 1, 1, static_cast<int64_t>(pixels.size()), 7});
}

std::array<double, 7> unit_weights() { return {1, 1, 1, 1, 1, 1, 1}; }

TEST(PartialLabelLoss, IsZeroWhenTheAllowedClassesHoldAllTheProbability) {
  // Logits: light and sign share everything, the other classes have none (to float precision).
  std::vector<float> shared(7, -40.f);
  shared[kLight] = shared[kSign] = 5.f;
  std::vector<float> allowed(7, 0.f);
  allowed[kLight] = allowed[kSign] = 1.f;
  torch::Tensor labelled;
  const torch::Tensor loss = partial_label_loss(one_frame({shared}), one_frame({allowed}), unit_weights(), &labelled);
  EXPECT_NEAR(loss.item<double>(), 0.0, 1e-6);
  EXPECT_EQ(labelled.item<float>(), 1.f);
}

TEST(PartialLabelLoss, DoesNotPenaliseEitherOfTheAllowedClasses) {
  std::vector<float> allowed(7, 0.f);
  allowed[kLight] = allowed[kSign] = 1.f;
  std::vector<float> says_light(7, 0.f), says_sign(7, 0.f);
  says_light[kLight] = 4.f;
  says_sign[kSign] = 4.f;
  const double light = partial_label_loss(one_frame({says_light}), one_frame({allowed}), unit_weights(), nullptr).item<double>();
  const double sign = partial_label_loss(one_frame({says_sign}), one_frame({allowed}), unit_weights(), nullptr).item<double>();
  EXPECT_NEAR(light, sign, 1e-6);
  // Known answer: -log((e^4 + 1) / (e^4 + 6)).
  EXPECT_NEAR(light, -std::log((std::exp(4.0) + 1) / (std::exp(4.0) + 6)), 1e-5);
  // Saying road instead costs more.
  std::vector<float> says_road(7, 0.f);
  says_road[kRoad] = 4.f;
  EXPECT_GT(partial_label_loss(one_frame({says_road}), one_frame({allowed}), unit_weights(), nullptr).item<double>(),
            light + 2.0);
}

TEST(PartialLabelLoss, OneAllowedClassIsCrossEntropyAndUnlabelledPixelsCountNothing) {
  std::vector<float> logits{1.f, 2.f, 0.5f, 0.f, 0.f, -1.f, 3.f};
  std::vector<float> road(7, 0.f), none(7, 0.f);
  road[kRoad] = 1.f;
  std::array<double, 7> weights = unit_weights();
  weights[kRoad] = 0.5;
  const torch::Tensor l = torch::tensor(logits);
  const double ce = -torch::log_softmax(l, 0)[kRoad].item<double>();
  torch::Tensor labelled;
  // The unlabelled pixel has huge logits for a class it does not allow: it must not matter.
  std::vector<float> wild(7, 0.f);
  wild[2] = 50.f;
  const torch::Tensor loss =
      partial_label_loss(one_frame({logits, wild}), one_frame({road, none}), weights, &labelled);
  EXPECT_NEAR(loss.item<double>(), 0.5 * ce, 1e-5);  // mean over the one labelled pixel
  // A frame with no label at all is flagged as such.
  const torch::Tensor none_loss = partial_label_loss(one_frame({logits}), one_frame({none}), weights, &labelled);
  EXPECT_EQ(none_loss.item<double>(), 0.0);
  EXPECT_EQ(labelled.item<float>(), 0.f);
}

TEST(StaticMotionLoss, PenalisesMotionOnlyWhereTheLabelCannotMove) {
  // Four pixels, all with moving logit 2: road, sky, vehicle, unlabelled.
  auto label = [](std::initializer_list<int> classes) {
    std::vector<float> a(7, 0.f);
    for (int c : classes) a[c] = 1.f;
    return a;
  };
  const torch::Tensor allowed = one_frame({label({kRoad}), label({kSky}), label({kVehicle}), label({})});
  const torch::Tensor logits = torch::full({1, 1, 1, 4}, 2.0);
  torch::Tensor labelled;
  const torch::Tensor loss = static_motion_loss(logits, allowed, &labelled);
  // Known answer: BCE towards 0 of logit 2 is log(1 + e^2), the mean over the two static pixels;
  // the vehicle (it may be parked or driving) and the unlabelled pixel teach nothing.
  EXPECT_NEAR(loss.item<double>(), std::log(1 + std::exp(2.0)), 1e-5);
  EXPECT_EQ(labelled.item<float>(), 1.f);
  // A frame showing only a vehicle has no static pixel: it is flagged as unlabelled.
  const torch::Tensor only_vehicle = static_motion_loss(torch::full({1, 1, 1, 1}, 2.0), one_frame({label({kVehicle})}), &labelled);
  EXPECT_EQ(only_vehicle.item<double>(), 0.0);
  EXPECT_EQ(labelled.item<float>(), 0.f);
}

// Two frames of a fronto-parallel wall at depth 5 seen by a camera of focal 20 px that moves
// sideways by 0.5 between them: a 2 px image shift. The texture varies only in the middle columns
// (constant near the edges), so border padding makes the warp exact everywhere.
constexpr int kH = 8, kW = 24;
constexpr double kFocal = 20, kDepth = 5, kShift = 0.5;

torch::Tensor texture(double shift_px) {
  torch::Tensor img = torch::empty({3, kH, kW});
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double u = std::clamp(x - shift_px, 5.0, kW - 6.0);
      img[0][y][x] = 0.5 + 0.4 * std::sin(u * 0.9);
      img[1][y][x] = 0.5 + 0.3 * std::cos(u * 0.5 + y * 0.3);
      img[2][y][x] = 0.2 + 0.03 * u;
    }
  return img;
}

torch::Tensor wall_points() {
  torch::Tensor p = torch::empty({kH, kW, 3});
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      p[y][x][0] = (x - (kW - 1) * 0.5) * kDepth / kFocal;
      p[y][x][1] = (y - (kH - 1) * 0.5) * kDepth / kFocal;
      p[y][x][2] = kDepth;
    }
  return p;
}

torch::Tensor camera_at(double x) {
  torch::Tensor T = torch::eye(4);
  T[0][3] = x;
  return T;
}

// Frame 0 at x = 0; frame 1 at x = kShift sees the wall kFocal * kShift / kDepth = 2 px to the left.
double two_frame_loss(double student_x) {
  const torch::Tensor frames = torch::stack({texture(0), texture(kFocal * kShift / kDepth)}).unsqueeze(0);
  const torch::Tensor points = torch::stack({wall_points(), wall_points()}).unsqueeze(0);
  const torch::Tensor poses = torch::stack({camera_at(0), camera_at(student_x)}).unsqueeze(0);
  return photometric_loss(points, poses, frames, PhotometricWeights{}).mean().item<double>();
}

TEST(PhotometricLoss, TheWallImpliesItsFocalLength) {
  EXPECT_NEAR(implied_focal(wall_points().unsqueeze(0)).item<double>(), kFocal, 1e-3);
}

TEST(PhotometricLoss, IsZeroForAnExactWarpAndGrowsWithThePoseError) {
  const double exact = two_frame_loss(-kShift);
  EXPECT_LT(exact, 1e-5);
  const double quarter = two_frame_loss(-kShift * 1.25), half = two_frame_loss(-kShift * 1.5);
  EXPECT_GT(quarter, exact + 1e-3);
  EXPECT_GT(half, quarter);
}

TEST(PhotometricLoss, AutoMaskingIgnoresPixelsThatDoNotChange) {
  // Two identical frames: the un-warped neighbour explains every pixel, so even a wrong pose costs
  // nothing (a static camera or a car at the ego's speed must not teach the depth).
  const torch::Tensor frames = torch::stack({texture(0), texture(0)}).unsqueeze(0);
  const torch::Tensor points = torch::stack({wall_points(), wall_points()}).unsqueeze(0);
  const torch::Tensor poses = torch::stack({camera_at(0), camera_at(1.0)}).unsqueeze(0);
  EXPECT_LT(photometric_loss(points, poses, frames, PhotometricWeights{}).max().item<double>(), 1e-4);
}

// A clip that states its camera is warped with that focal length, not the one the point map
// implies: two copies of the wall's clip, the first said to have a 40 px camera (twice the wall's),
// the second unknown. The first now projects the 2 px shift to 4 px and pays for it; the second is
// warped as before, exactly.
TEST(PhotometricLoss, AKnownFocalLengthReplacesTheImpliedOneClipByClip) {
  const torch::Tensor frames = torch::stack({texture(0), texture(kFocal * kShift / kDepth)}).unsqueeze(0).repeat({2, 1, 1, 1, 1});
  const torch::Tensor points = torch::stack({wall_points(), wall_points()}).unsqueeze(0).repeat({2, 1, 1, 1, 1});
  const torch::Tensor poses = torch::stack({camera_at(0), camera_at(-kShift)}).unsqueeze(0).repeat({2, 1, 1, 1});
  const torch::Tensor loss =
      photometric_loss(points, poses, frames, PhotometricWeights{}, torch::tensor({2 * kFocal, 0.0}));
  EXPECT_GT(loss[0].min().item<double>(), 1e-3);
  EXPECT_LT(loss[1].max().item<double>(), 1e-5);
  // The wall's true focal length given as known: exact again.
  EXPECT_LT(photometric_loss(points, poses, frames, PhotometricWeights{}, torch::tensor({kFocal, kFocal})).max().item<double>(),
            1e-5);
}

// The photometric term weighs its future frames by photometric_future, not the distillation's
// omega: three frames of the wall, the last a "future" one with a wrong camera, so only it pays.
TEST(PhotometricLoss, ItsFutureFramesAreWeighedByTheirOwnOmega) {
  const torch::Tensor frames =
      torch::stack({texture(0), texture(kFocal * kShift / kDepth), texture(2 * kFocal * kShift / kDepth)}).unsqueeze(0);
  StudentOutputs student;
  student.local_points = torch::stack({wall_points(), wall_points(), wall_points()}).unsqueeze(0);
  student.poses = torch::stack({camera_at(0), camera_at(-kShift), camera_at(-3 * kShift)}).unsqueeze(0);
  TeacherTargets targets;
  targets.frames = frames;
  ActiveLosses active;
  active.points = active.confidence = active.pose = active.rays = false;
  const torch::Tensor per_frame = photometric_loss(student.local_points, student.poses, frames, PhotometricWeights{});
  const double observed = per_frame.index({0, Slice(0, 2)}).mean().item<double>(), future = per_frame[0][2].item<double>();
  ASSERT_GT(future, 1e-3);
  LossWeights weights;
  weights.photometric_future = 1.0;
  EXPECT_NEAR(lfg_loss(student, targets, weights, active, 2).photometric.item<double>(), observed + future, 1e-6);
  weights.photometric_future = 10.0;
  EXPECT_NEAR(lfg_loss(student, targets, weights, active, 2).photometric.item<double>(), observed + 10 * future, 1e-5);
}

// The wall's points with rays bent off the pinhole, as the street students' are on real frames: each
// point's image lands up to 1.5 px from its own pixel (more to the right and lower down).
torch::Tensor bent_wall_points() {
  torch::Tensor p = wall_points();
  const torch::Tensor u = torch::arange(kW, torch::kFloat).view({1, kW}) / (kW - 1);
  const torch::Tensor v = torch::arange(kH, torch::kFloat).view({kH, 1}) / (kH - 1);
  p.select(-1, 0).add_(1.5 * u * u * kDepth / kFocal);
  p.select(-1, 1).add_((0.5 + v) * kDepth / kFocal);
  return p;
}

TEST(ResidualWarp, IsTheIdentityForAStillCameraHoweverTheRaysAreBent) {
  const torch::Tensor source = texture(0).unsqueeze(0), focal = torch::full({1}, kFocal);
  const torch::Tensor still = torch::eye(4).unsqueeze(0), bent = bent_wall_points().unsqueeze(0);
  EXPECT_LT((warp_source(source, bent, still, focal, Warp::kResidual) - source).abs().max().item<double>(), 1e-5);
  // Projected, the bent rays shift the image though nothing moved.
  EXPECT_GT((warp_source(source, bent, still, focal, Warp::kProjected) - source).abs().max().item<double>(), 0.05);
}

TEST(ResidualWarp, MovesEachPixelByTheMotionOfItsPoint) {
  // The wall's true pinhole: both warps are the same. Bent rays: the residual warp still rebuilds
  // the 2 px sideways shift exactly, the projected one does not.
  const torch::Tensor source = texture(kFocal * kShift / kDepth).unsqueeze(0), target = texture(0).unsqueeze(0);
  const torch::Tensor to_source = camera_at(kShift).unsqueeze(0), focal = torch::full({1}, kFocal);
  const torch::Tensor pinhole = wall_points().unsqueeze(0), bent = bent_wall_points().unsqueeze(0);
  EXPECT_LT((warp_source(source, pinhole, to_source, focal, Warp::kResidual) -
             warp_source(source, pinhole, to_source, focal, Warp::kProjected)).abs().max().item<double>(), 1e-5);
  EXPECT_LT((warp_source(source, bent, to_source, focal, Warp::kResidual) - target).abs().max().item<double>(), 1e-4);
  EXPECT_GT((warp_source(source, bent, to_source, focal, Warp::kProjected) - target).abs().max().item<double>(), 0.05);
  // And the loss: zero for the right motion with bent rays, growing with the pose error (the camera's
  // focal given, as the bent rays imply another).
  const torch::Tensor frames = torch::stack({texture(0), texture(kFocal * kShift / kDepth)}).unsqueeze(0);
  const torch::Tensor points = torch::stack({bent_wall_points(), bent_wall_points()}).unsqueeze(0);
  PhotometricWeights residual;
  residual.warp = Warp::kResidual;
  auto loss = [&](double x) {
    const torch::Tensor poses = torch::stack({camera_at(0), camera_at(x)}).unsqueeze(0);
    return photometric_loss(points, poses, frames, residual, torch::full({1}, kFocal)).mean().item<double>();
  };
  EXPECT_LT(loss(-kShift), 1e-5);
  EXPECT_GT(loss(-kShift * 1.25), 1e-3);
  EXPECT_GT(loss(-kShift * 1.5), loss(-kShift * 1.25));
}

TEST(DepthConsistency, IsZeroForAgreeingDepthsAndMeasuresAScaleDrift) {
  const torch::Tensor to_source = camera_at(-kShift).unsqueeze(0), focal = torch::full({1}, kFocal);
  const torch::Tensor target = wall_points().unsqueeze(0);
  EXPECT_LT(depth_inconsistency(target, target, to_source, focal).item<double>(), 1e-6);
  // The source frame believes the same wall is 1.2 times as far (the same image: the same focal):
  // |5 - 6| / (5 + 6) at every pixel that lands inside it.
  EXPECT_NEAR(depth_inconsistency(target * 1.2, target, to_source, focal).item<double>(), 1.0 / 11.0, 1e-5);
}

TEST(PhotometricLoss, TheConsistencyTermCostsOnlyADepthScaleTheNeighbourDoesNotShare) {
  const torch::Tensor frames = torch::stack({texture(0), texture(kFocal * kShift / kDepth)}).unsqueeze(0);
  const torch::Tensor poses = torch::stack({camera_at(0), camera_at(-kShift)}).unsqueeze(0);
  PhotometricWeights with_geometry;
  with_geometry.geometry = 0.5;
  const torch::Tensor agreeing = torch::stack({wall_points(), wall_points()}).unsqueeze(0);
  EXPECT_LT(photometric_loss(agreeing, poses, frames, with_geometry).max().item<double>(), 1e-5);
  // Frame 1's depth 1.2 times too far. Without the term only its own reprojection sees it; with it,
  // both frames pay 0.5 * 1/11 on top.
  const torch::Tensor drifting = torch::stack({wall_points(), wall_points() * 1.2}).unsqueeze(0);
  const torch::Tensor without = photometric_loss(drifting, poses, frames, PhotometricWeights{});
  const torch::Tensor with = photometric_loss(drifting, poses, frames, with_geometry);
  EXPECT_NEAR((with - without)[0][0].item<double>(), 0.5 / 11.0, 1e-4);
  EXPECT_NEAR((with - without)[0][1].item<double>(), 0.5 / 11.0, 1e-4);
}

// [1,1,H,W,3] points along the rays of a pinhole (focal f, principal point cx, cy) at random depths.
torch::Tensor pinhole_points(int64_t h, int64_t w, double f, double cx, double cy) {
  const torch::Tensor u = torch::arange(w, torch::kDouble).view({1, w}).expand({h, w});
  const torch::Tensor v = torch::arange(h, torch::kDouble).view({h, 1}).expand({h, w});
  const torch::Tensor z = torch::rand({h, w}, torch::kDouble) * 40 + 1;
  return torch::stack({(u - cx) / f * z, (v - cy) / f * z, z}, -1).view({1, 1, h, w, 3});
}

TEST(PinholeLoss, IsZeroForACentredPinholeAtAnyDepths) {
  torch::manual_seed(3);
  const int64_t h = 32, w = 56;
  EXPECT_LT(pinhole_loss(pinhole_points(h, w, 0.9 * w, (w - 1) * 0.5, (h - 1) * 0.5)).item<double>(), 1e-9);
}

// A focal length wider than 90 degrees is held at the bound: the loss is the mean distance of each
// pixel's rays to those of the 0.5 w pinhole, |u - cx| (1/f - 1/f_min) + |v - cy| (1/f - 1/f_min).
TEST(PinholeLoss, HoldsTheFocalLengthWithinTheFieldOfViewBounds) {
  torch::manual_seed(4);
  const int64_t h = 16, w = 24;
  const double cx = (w - 1) * 0.5, cy = (h - 1) * 0.5, f = 0.25 * w, f_min = kPinholeMinFocal * w;
  double expected = 0;
  for (int64_t v = 0; v < h; ++v)
    for (int64_t u = 0; u < w; ++u) expected += (std::abs(u - cx) + std::abs(v - cy)) * (1 / f - 1 / f_min);
  expected /= h * w;
  EXPECT_NEAR(pinhole_loss(pinhole_points(h, w, f, cx, cy)).item<double>(), expected, 1e-9 * expected);
}

// Where the clip states its focal length the rays are pulled to that pinhole, whatever the point map
// implies: a 0.9 w pinhole said to be a 1.8 w one is |u - cx| (1/0.9w - 1/1.8w) + |v - cy| (...)
// away; the batch's second clip, of unknown focal, keeps its own and costs nothing.
TEST(PinholeLoss, TakesTheClipsFocalLengthWhereItIsKnown) {
  torch::manual_seed(6);
  const int64_t h = 16, w = 24;
  const double cx = (w - 1) * 0.5, cy = (h - 1) * 0.5, f = 0.9 * w, known = 1.8 * w;
  double expected = 0;
  for (int64_t v = 0; v < h; ++v)
    for (int64_t u = 0; u < w; ++u) expected += (std::abs(u - cx) + std::abs(v - cy)) * (1 / f - 1 / known);
  expected /= h * w;
  const torch::Tensor points = torch::cat({pinhole_points(h, w, f, cx, cy), pinhole_points(h, w, f, cx, cy)});
  const torch::Tensor loss = pinhole_loss(points, torch::tensor({known, 0.0}, torch::kDouble));
  EXPECT_NEAR(loss[0][0].item<double>(), expected, 1e-9 * expected);
  EXPECT_LT(loss[1][0].item<double>(), 1e-9);
}

// The rays lfg-street-2 gave on real frames: everything looking down (principal point far above the
// image). They are far from a centred pinhole, and descending the loss makes them one.
TEST(PinholeLoss, PullsRaysThatLookDownIntoACentredPinhole) {
  torch::manual_seed(5);
  const int64_t h = 16, w = 28;
  torch::Tensor points = pinhole_points(h, w, 2.0 * w, (w - 1) * 0.5, -1.5 * h).to(torch::kFloat).requires_grad_(true);
  const double before = pinhole_loss(points).item<double>();
  EXPECT_GT(before, 0.5);
  torch::optim::Adam adam({points}, torch::optim::AdamOptions(0.2));
  for (int i = 0; i < 500; ++i) {
    adam.zero_grad();
    pinhole_loss(points).sum().backward();
    adam.step();
  }
  EXPECT_LT(pinhole_loss(points).item<double>(), 0.02 * before);
}

}  // namespace
}  // namespace lfg::train
