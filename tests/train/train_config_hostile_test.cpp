// Hostile training configs (issue 17): each value here once divided by zero (SIGFPE) or made the
// synthetic street be built forever. Each must be refused by key, naming the config file.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "recon/train/train_config.h"
#include "tests/common/test_support.h"

namespace lfg::train {
namespace {

using lfg::test::expect_file_error;

std::string config_with(const std::string& model_extra, const std::string& top_extra) {
  return R"({"model": {"enc_embed_dim": 64, "enc_depth": 1, "dec_embed_dim": 64, "dec_depth": 2, "dec_num_heads": 4,
                       "head_dec_embed_dim": 64, "head_dec_depth": 1, "head_dec_num_heads": 4, "ar_n_layers": 1)" +
         model_extra + "}" + top_extra + "}";
}

TEST(TrainConfigHostile, ZeroPatchAndHeadCountsAreRefused) {
  for (const std::string extra : {R"(, "patch_size": 0)", R"(, "ar_n_heads": 0)", R"(, "enc_num_heads": 0)",
                                  R"(, "patch_size": -14)", R"(, "enc_mlp_ratio": -1)", R"(, "enc_embed_dim": 100000000)",
                                  // fuzz_train_config: 4 x this overflowed the MLP width (UBSan)
                                  R"(, "head_dec_embed_dim": 646400000, "head_dec_num_heads": 1)"}) {
    SCOPED_TRACE(extra);
    expect_file_error([&] { parse_train_config(config_with(extra, ""), "hostile.json"); }, "hostile.json");
  }
}

TEST(TrainConfigHostile, StartFramesAndSizesOutOfRangeAreRefused) {
  for (const std::string extra :
       {R"(, "data": {"max_start_frame": -1})", R"(, "data": {"max_start_frame": -100})",
        R"(, "data": {"max_start_frame": 2000000000})", R"(, "data": {"hz": [1e308]})",
        R"(, "data": {"render_threads": 0})", R"(, "data": {"validation_clips": -3})", R"(, "batch": 100000000)",
        R"(, "observed": 2000000000)", R"(, "input_width": 1400000, "input_height": 126)"}) {
    SCOPED_TRACE(extra);
    expect_file_error([&] { parse_train_config(config_with("", extra), "hostile.json"); }, "hostile.json");
  }
}

TEST(TrainConfigHostile, IntegersOutOfTheirTypeAreRefused) {
  // fuzz_train_config: 2.2e38 for an int key was converted with undefined behaviour (UBSan).
  for (const std::string extra : {R"(, "batch": 2.2e38)", R"(, "batch": 2.5)", R"(, "seed": -1)",
                                  R"(, "observed": 18446744073709551615)", R"(, "checkpoint_every": 4294967296)"}) {
    SCOPED_TRACE(extra);
    const std::string m = expect_file_error([&] { parse_train_config(config_with("", extra), "hostile.json"); }, "hostile.json");
    EXPECT_NE(m.find("must be a whole number"), std::string::npos) << m;
  }
  expect_file_error([] { parse_train_config(config_with(R"(, "enc_depth": 1e300)", ""), "hostile.json"); }, "hostile.json");
}

// Issue 32: lr -1 gave a LibTorch stack, lr 1e308 "value cannot be converted to type float without
// overflow" naming no key.
TEST(TrainConfigHostile, OptimizerValuesOutOfRangeAreRefusedByKey) {
  for (const auto& [extra, key] : std::vector<std::pair<std::string, std::string>>{
           {R"(, "optimizer": {"lr": -1})", "optimizer.lr"},
           {R"(, "optimizer": {"lr": 1e308})", "optimizer.lr"},
           {R"(, "optimizer": {"lr": 0})", "optimizer.lr"},
           {R"(, "optimizer": {"weight_decay": -0.1})", "optimizer.weight_decay"},
           {R"(, "optimizer": {"beta1": 1})", "optimizer.beta1"},
           {R"(, "optimizer": {"beta2": -1})", "optimizer.beta2"},
           {R"(, "optimizer": {"eps": 0})", "optimizer.eps"},
           {R"(, "optimizer": {"warmup_steps": -5})", "optimizer.warmup_steps"},
           {R"(, "optimizer": {"warmup_start": 2})", "optimizer.warmup_start"},
           {R"(, "optimizer": {"final_lr": 1e300})", "optimizer.final_lr"},
           {R"(, "optimizer": {"grad_clip": 0})", "optimizer.grad_clip"}}) {
    SCOPED_TRACE(extra);
    const std::string m = expect_file_error([&] { parse_train_config(config_with("", extra), "hostile.json"); }, "hostile.json");
    EXPECT_NE(m.find("config " + key + " must be"), std::string::npos) << m;
  }
}

TEST(TrainConfigHostile, ConfigFileThatIsADeviceIsRefused) {
  expect_file_error([] { load_train_config("/dev/zero"); }, "/dev/zero");
}

TEST(TrainConfigHostile, TheValidBaseConfigParses) {
  EXPECT_NO_THROW(parse_train_config(config_with("", ""), "ok.json"));
}

}  // namespace
}  // namespace lfg::train
