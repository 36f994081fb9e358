#pragma once
// INTERNAL header (includes torch): the street student's dense heads (ModelConfig::street_encoder).
// pi3's LinearPts3d predicts each patch's pixels from its token alone, so its maps are made of
// patch-sized blocks that do not follow image edges. A fine head starts from the same head-decoder
// tokens (1/patch), and on the way up to 1/4 adds ESPNetv2's own levels of the frame, 1/16, 1/8
// and 1/4 (FineSkips), so a depth step or a class border lands where the image has one:
//   tokens -> proj (w) -> x2 + level4 -> 3x3 -> x2 + level3 -> 3x3 -> x2 -> narrow (w/2) + level2
//   -> 3x3 -> 1x1 to the channels -> bilinear to the input size.
// Future frames have no image: they take the last observed frame's levels (the scene they continue).
#include <torch/torch.h>

#include "recon/model/espnetv2.h"
#include "recon/model/model_config.h"

namespace lfg::net {

// The encoder levels of each frame projected to the fine heads' widths: [F, w, H/16, W/16],
// [F, w, H/8, W/8], [F, w/2, H/4, W/4].
struct FineSkips {
  torch::Tensor at16, at8, at4;
  // The skips of `frames` frames of `batch` sequences from those of their `observed` first frames
  // ([batch * observed, ...] in): frames past the observed ones repeat the last observed frame's.
  FineSkips extended(int64_t batch, int64_t observed, int64_t frames) const;
};

// 1x1 projections of levels 4, 3 and 2 (registered as fine_skips.level4 .. level2), shared by all
// fine heads so each level is projected once per frame.
class FineSkipProjectionImpl : public torch::nn::Module {
 public:
  explicit FineSkipProjectionImpl(int64_t width);
  FineSkips forward(const espnet::EncoderLevels& levels);
  torch::nn::Conv2d level4{nullptr}, level3{nullptr}, level2{nullptr};
};
TORCH_MODULE(FineSkipProjection);

class FineHeadImpl : public torch::nn::Module {
 public:
  FineHeadImpl(int64_t in_dim, int64_t width, int64_t channels);
  // tokens [F, rows*cols, in_dim] (registers removed) -> [F, height, width, channels].
  torch::Tensor forward(const torch::Tensor& tokens, int64_t rows, int64_t cols, const FineSkips& skips,
                        int64_t height, int64_t width);
  torch::nn::Linear proj{nullptr};
  torch::nn::Conv2d refine16{nullptr}, refine8{nullptr}, narrow{nullptr}, refine4{nullptr}, out{nullptr};
};
TORCH_MODULE(FineHead);

}  // namespace lfg::net
