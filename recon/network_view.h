#pragma once
// How a source frame becomes the network's input, in one place: a rectangle of the source frame
// (a centre crop, or a padded frame larger than the source) scaled to the network's size. The
// predictor makes its inputs with it, fusion and figures pair clip pixels with prediction pixels
// through it, and a prediction records it (its options JSON, key "network_view") so later commands
// cut the clip the same way. No LibTorch here: recon/fusion uses it too.
//
// Pixel convention: pixel centres at 0..W-1 (as fit_intrinsics and the synthetic world), so a source
// pixel u maps to (u - x + 0.5) * sx - 0.5 in the network image, which is what cv::resize samples.
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "recon/prediction.h"

namespace lfg {

struct InputSize {
  int width = 0, height = 0;
  bool operator==(const InputSize& o) const { return width == o.width && height == o.height; }
  std::string text() const { return std::to_string(width) + "x" + std::to_string(height); }
};

// The network's one rule on its input: both sides positive multiples of its patch (pi3: 14 pixels).
// Empty when SIZE keeps it, else what is wrong ("... is not a positive multiple of the patch size 14").
std::string patch_size_problem(InputSize size, int patch);

// What is done to a frame whose aspect ratio is not the network's: centre-crop it to the network's
// aspect (nothing squashed, the edges lost) or pad it with black (everything kept, black bars).
enum class AspectMode { Crop, Pad };
AspectMode parse_aspect_mode(const std::string& text);  // "crop" | "pad"; throws lfg::Error otherwise
const char* aspect_mode_name(AspectMode mode);

struct NetworkView {
  enum class Kind {
    Whole,  // the whole frame resized (pi3's size rule, which keeps the aspect as well as the patch grid allows)
    Crop,   // a centre crop to the network's aspect
    Pad,    // the frame centred on a black canvas of the network's aspect
  };
  Kind kind = Kind::Whole;
  int source_width = 0, source_height = 0;  // the clip's frames
  int width = 0, height = 0;                // the network input
  // Source rectangle that fills the network input, in whole source pixels: inside the frame for a
  // crop, around it (negative x or y) for a pad, the frame itself for Whole.
  cv::Rect region;

  double scale_x() const { return static_cast<double>(width) / region.width; }
  double scale_y() const { return static_cast<double>(height) / region.height; }
  Eigen::Vector2d to_network(const Eigen::Vector2d& source_pixel) const;
  Eigen::Vector2d to_source(const Eigen::Vector2d& network_pixel) const;
  // Pinhole intrinsics of the source camera as seen by the network (fx*sx, cx through the map).
  Intrinsics to_network(const Intrinsics& source) const;
  // True where a network pixel's centre lies outside the source frame (padding: no scene there).
  bool is_padding(int x, int y) const;
  // The network input: 8-bit RGB cut (or padded) to `region` and resized to width x height
  // (resize_for_network). A frame of another size than source_width x source_height is an error.
  cv::Mat apply(const cv::Mat& rgb) const;
  // A label image (one integer per pixel) through the same rectangle, resized nearest-neighbour so
  // no label is blended; padding gets 0.
  cv::Mat apply_labels(const cv::Mat& labels) const;

  nlohmann::json to_json() const;
  static NetworkView from_json(const nlohmann::json& j);  // throws lfg::Error on a malformed object

 private:
  cv::Mat cut(const cv::Mat& image) const;  // `region` of the frame, zero outside it
};

// The view of a source_width x source_height frame for a network input of `size`: the largest
// centred rectangle of the network's aspect inside the frame (Crop) or the smallest around it (Pad).
// A frame of the network's aspect (up to rounding to whole pixels) gives the whole frame.
NetworkView fit_network_view(int source_width, int source_height, int width, int height, AspectMode mode);
// The whole frame resized to width x height whatever its aspect (pi3's rule, and predictions made
// before views were recorded).
NetworkView whole_frame_view(int source_width, int source_height, int width, int height);
// The view a prediction was made with (its options' "network_view"), for source frames of
// source_width x source_height. A prediction without one (ground truth, older files) was made by
// resizing the whole frame. Throws lfg::Error when the recorded source size is not the given one
// (a clip other than the one the prediction came from).
NetworkView prediction_network_view(const Prediction& prediction, int source_width, int source_height);

// RGB 8-bit frame at `size`: returned as is when it already has the size, otherwise resized with
// INTER_AREA when shrinking both axes (anti-aliased, like PIL's LANCZOS on a downscale) and
// Lanczos-4 otherwise. (No crop: NetworkView::apply crops first.)
cv::Mat resize_for_network(const cv::Mat& rgb, InputSize size);

}  // namespace lfg
