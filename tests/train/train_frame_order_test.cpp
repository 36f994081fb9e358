// The optional frame-order table (ModelConfig::frame_order_rows): without it the trunk is
// permutation-equivariant, as pi3 is by design, so a network cannot tell which frame came first
// from anything but correspondences; with it, the order of the observed frames reaches every token.
// (In the train area because it needs LibTorch, which the model tests keep out.)
#include <gtest/gtest.h>

#include "recon/error.h"
#include "recon/model/net.h"
#include "recon/model/safetensors.h"
#include "tests/common/test_support.h"
#include "tests/model/model_tiny.h"

namespace lfg {
namespace {

namespace fs = std::filesystem;
using torch::indexing::Slice;

ModelConfig ordered_config(int rows) {
  ModelConfig c = test::tiny_config(true);
  c.frame_order_rows = rows;
  return c;
}

net::NetOutputs observed_outputs(net::Pi3Net& net, const torch::Tensor& images) {
  torch::NoGradGuard no_grad;
  return net->forward(images, 0);
}

// Camera-to-world poses of frames a and b, as the pose of b seen from a (invariant to the world frame).
torch::Tensor relative(const torch::Tensor& poses, int a, int b) {
  return torch::matmul(torch::inverse(poses[0][a]), poses[0][b]);
}

TEST(TrainFrameOrder, WithoutTheTableReorderedFramesGiveReorderedOutputs) {
  const fs::path dir = test::scratch_dir("frame_order_none");
  net::Pi3Net net = net::load_net(test::write_tiny_model(dir / "m.safetensors", true));
  torch::manual_seed(1);
  const torch::Tensor images = torch::rand({1, 3, 3, 28, 42});
  const torch::Tensor order = torch::tensor({2, 0, 1});
  const net::NetOutputs a = observed_outputs(net, images);
  const net::NetOutputs b = observed_outputs(net, images.index_select(1, order));
  // Frame k of the reordered clip is frame order[k] of the original.
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(torch::allclose(b.local_points[0][k], a.local_points[0][order[k].item<int64_t>()], 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(relative(b.camera_poses, 1, 2), relative(a.camera_poses, 0, 1), 1e-3, 1e-4));
}

TEST(TrainFrameOrder, TheTableMakesTheOutputDependOnTheOrder) {
  const fs::path dir = test::scratch_dir("frame_order_table");
  const fs::path path = dir / "m.safetensors";
  write_random_weights(path, ordered_config(3), 11);
  ModelConfig read;
  net::Pi3Net net = net::load_net(path, &read);
  EXPECT_EQ(read.frame_order_rows, 3);
  EXPECT_NE(read.to_json().find("\"frame_order_embedding\":3"), std::string::npos);
  EXPECT_EQ(ModelConfig{}.to_json().find("frame_order"), std::string::npos) << "pi3 and LFG keep their metadata";
  torch::manual_seed(1);
  const torch::Tensor images = torch::rand({1, 3, 3, 28, 42});
  const torch::Tensor order = torch::tensor({2, 0, 1});
  const net::NetOutputs a = observed_outputs(net, images);
  const net::NetOutputs b = observed_outputs(net, images.index_select(1, order));
  const double change = (b.local_points[0][0] - a.local_points[0][2]).abs().max().item<double>();
  EXPECT_GT(change, 1e-3) << "frame 2 shown first must not give the same point map";

  // A zero table is exactly the network without one: a student can start from an init without it.
  {
    torch::NoGradGuard no_grad;
    net->frame_order_embed.zero_();
  }
  const net::NetOutputs z = observed_outputs(net, images);
  const net::NetOutputs zb = observed_outputs(net, images.index_select(1, order));
  EXPECT_TRUE(torch::allclose(zb.local_points[0][0], z.local_points[0][2], 1e-4, 1e-5));
}

TEST(TrainFrameOrder, MoreObservedFramesThanTheTableIsAnError) {
  const fs::path dir = test::scratch_dir("frame_order_rows");
  const fs::path path = dir / "m.safetensors";
  write_random_weights(path, ordered_config(2), 3);
  net::Pi3Net net = net::load_net(path);
  torch::NoGradGuard no_grad;
  EXPECT_NO_THROW(net->forward(torch::rand({1, 2, 3, 28, 42}), 1));
  try {
    net->forward(torch::rand({1, 3, 3, 28, 42}), 0);
    FAIL() << "three frames through a two-row table";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("at most 2 observed frames"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lfg
