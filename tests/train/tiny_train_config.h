#pragma once
// The training config of a CI-sized student, for the trainer's tests: a very small LFG (the lfg-tiny
// fixture's widths) on 56x42 frames, 2 observed + 1 future, with the given "data" members and
// further top-level members (`extra`, starting with a comma).
#include <string>

namespace lfg::train {

inline std::string tiny_train_config(const std::string& extra,
                                     const std::string& data = R"("validation_clips": 1, "max_start_frame": 5)") {
  return R"({
    "model": {"enc_embed_dim": 32, "enc_depth": 1, "enc_num_heads": 2, "enc_img_size": 56,
              "dec_embed_dim": 32, "dec_depth": 2, "dec_num_heads": 2,
              "head_dec_embed_dim": 32, "head_dec_depth": 1, "head_dec_num_heads": 2,
              "point_dec_out_dim": 32, "camera_dec_out_dim": 16,
              "ar_n_layers": 1, "ar_n_heads": 4, "ar_d_ff": 96, "ar_max_spatial_len": 32,
              "segmentation_num_classes": 7, "motion_channels": 1},
    "input_width": 56, "input_height": 42, "observed": 2, "future": 1, "batch": 1, "threads": 1,
    "data": {)" + data + "}" + extra + "}";
}

}  // namespace lfg::train
