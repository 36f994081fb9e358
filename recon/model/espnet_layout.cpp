#include "recon/model/espnet_layout.h"

namespace lfg::espnet {
namespace {

using Tensors = std::vector<std::pair<std::string, Shape>>;

void add_bn(Tensors& t, const std::string& name, int64_t channels) {
  t.push_back({name + ".weight", {channels}});
  t.push_back({name + ".bias", {channels}});
  t.push_back({name + ".running_mean", {channels}});
  t.push_back({name + ".running_var", {channels}});
  t.push_back({name + ".num_batches_tracked", {}});
}

// EspUnit: conv (no bias), optional BatchNorm, optional PReLU.
void add_unit(Tensors& t, const std::string& name, int64_t in, int64_t out, int64_t kernel, int64_t groups, bool bn,
              bool act) {
  t.push_back({name + ".conv.weight", {out, in / groups, kernel, kernel}});
  if (bn) add_bn(t, name + ".bn", out);
  if (act) t.push_back({name + ".act.weight", {out}});
}

void add_eesp(Tensors& t, const std::string& p, int64_t in, int64_t out) {
  const int64_t n = out / kBranches;
  add_unit(t, p + "proj_1x1", in, n, 1, kBranches, true, true);
  for (int64_t i = 0; i < kBranches; ++i) add_unit(t, p + "spp_dw." + std::to_string(i), n, n, 3, n, false, false);
  add_unit(t, p + "conv_1x1_exp", out, out, 1, kBranches, true, false);
  add_bn(t, p + "br_after_cat.bn", out);
  t.push_back({p + "br_after_cat.act.weight", {out}});
  t.push_back({p + "module_act.weight", {out}});
}

void add_downsampler(Tensors& t, const std::string& p, int64_t in, int64_t out) {
  add_eesp(t, p + "eesp.", in, out - in);
  add_unit(t, p + "inp_reinf.0", kImageChannels, kImageChannels, 3, 1, true, true);
  add_unit(t, p + "inp_reinf.1", kImageChannels, out, 1, 1, true, false);
  t.push_back({p + "act.weight", {out}});
}

}  // namespace

void add_encoder_tensors(Tensors& t, const std::string& p) {
  const int64_t* c = kLevelChannels;
  add_unit(t, p + "level1", kImageChannels, c[0], 3, 1, true, true);
  add_downsampler(t, p + "level2_0.", c[0], c[1]);
  add_downsampler(t, p + "level3_0.", c[1], c[2]);
  for (int i = 0; i < kLevel3Units; ++i) add_eesp(t, p + "level3." + std::to_string(i) + ".", c[2], c[2]);
  add_downsampler(t, p + "level4_0.", c[2], c[3]);
  for (int i = 0; i < kLevel4Units; ++i) add_eesp(t, p + "level4." + std::to_string(i) + ".", c[3], c[3]);
}

}  // namespace lfg::espnet
