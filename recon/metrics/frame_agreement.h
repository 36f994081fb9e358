#pragma once
// How well a fused scene, drawn through each observed camera, agrees with the frame that camera saw:
// the score `lfg4d eval --scene DIR --photometric` gives a clip without ground truth. A scene whose
// windows are chained wrongly (a pile of frames, a false turn) or whose depth is wrong puts other
// frames' points where this frame saw something else, so its picture through this camera blurs and
// ghosts. Scored on held-out frames (`lfg4d fuse --hold-out K`: frames the clouds were not built
// from) it is a novel-view score; on every frame, each frame's own points are in the scene too, so it
// is only a consistency score. Either way, read it as a comparison between settings or models on the
// same clip, beside its reference (below).
//
// Conventions (also in the report):
//  - covered pixels: drawn alpha >= 0.5 (sky is hidden by the renderer's default filter, so it is
//    mostly uncovered); the drawn colour is un-premultiplied there;
//  - the picture scored: the drawn colour on covered pixels, the frame's mean colour elsewhere (the
//    best constant guess), so a drawn point raises the score only where it predicts its pixel better
//    than that: leaving pixels out helps only where what was drawn there was worse than a flat colour;
//  - PSNR (peak 255) of that picture's RGB over the whole image, and, apart, over the covered pixels
//    only (psnr_covered: how good what is drawn is, whatever it leaves out);
//  - SSIM (Wang et al. 2004: 11x11 Gaussian window, sigma 1.5, K1 0.01, K2 0.03) of the picture's
//    luminance, averaged over the whole image;
//  - reference: the previous observed frame's image as the picture of this frame (what showing the last
//    frame would give; the first frame has none);
//  - frames covering less than 1 % of the image are counted as empty and left out of the means.
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace lfg::metrics {

inline constexpr double kMinFrameCoverage = 0.01;

struct ImageAgreement {
  double psnr = 0, psnr_covered = 0, ssim = 0;
};

// DRAWN: RGB8 picture, COVERED: 8-bit mask (non-zero = drawn), FRAME: RGB8, all the same size.
// Throws lfg::Error when the sizes or types differ or nothing is covered.
ImageAgreement image_agreement(const cv::Mat& drawn, const cv::Mat& covered, const cv::Mat& frame);

// Splits a premultiplied RGBA8 rendering into its un-premultiplied RGB8 picture and its covered mask.
void split_rendering(const cv::Mat& rgba, cv::Mat& rgb, cv::Mat& covered);

struct FrameAgreement {
  int frame_index = 0;
  double time = 0;
  double coverage = 0;          // fraction of the image covered
  ImageAgreement scene;         // the scene's picture against the frame
  bool has_previous = false;
  ImageAgreement previous;      // the previous observed frame against the frame (reference)
};

struct PhotometricReport {
  std::string source;  // the scene folder
  int width = 0, height = 0;
  bool held_out = false;               // the frames scored are the scene's held-out ones
  std::vector<FrameAgreement> frames;  // observed frames in frame order
  int scored = 0, empty = 0;           // frames with coverage at or above / below kMinFrameCoverage
  double mean_coverage = 0;
  double mean_psnr = 0, median_psnr = 0, mean_psnr_covered = 0, mean_ssim = 0;  // scored frames
  int compared = 0;                                        // scored frames with a previous frame
  double previous_mean_psnr = 0, previous_mean_ssim = 0;   // over those
  double scene_mean_psnr_compared = 0;                      // the scene's mean PSNR over the same frames
  int beats_previous = 0;                                  // of those, frames whose scene PSNR is higher
  std::vector<int> worst;  // frame indices of the (up to) five lowest scene PSNRs, lowest first
};

// Fills the report's summary from its frames.
void summarise(PhotometricReport& report);

nlohmann::json photometric_report_json(const PhotometricReport& report);
std::string photometric_report_table(const PhotometricReport& report);

// Documentation of every JSON key, for `lfg4d eval --help` and docs/evaluation.md.
extern const char* const kPhotometricJsonKeys;

}  // namespace lfg::metrics
