#include "recon/metrics/frame_agreement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "recon/error.h"
#include "recon/metrics/evaluate.h"

namespace lfg::metrics {

const char* const kPhotometricJsonKeys = R"(Photometric JSON keys (lfg4d eval --scene DIR --photometric, --json); null = not computed:
  mode                              "photometric"
  source                            the scene folder
  width, height                     the size each frame was drawn and scored at (its camera's)
  held_out                          true: only the frames the scene holds out (fuse --hold-out K) are scored;
                                    false: it holds none out, and every observed frame is scored
  conventions.{drawing,covered,picture,psnr,ssim,reference,empty}   how each figure was computed
  frames_scored, frames_empty       observed frames scored, and those covering under 1 % of the image
  mean_coverage                     mean fraction of each frame covered by the drawn scene
  scene.{mean_psnr,median_psnr,mean_ssim}   the scene through each camera against its frame, holes at the
                                    frame's mean colour, over the whole image (dB; SSIM in [-1,1])
  scene.mean_psnr_covered           the same PSNR over the covered pixels only
  reference.{frames,mean_psnr,mean_ssim}    the previous observed frame against each frame with one
  reference.scene_mean_psnr         the scene's mean PSNR over those same frames
  reference.scene_beats_previous    how many of those frames the scene's picture scores higher than the previous frame
  worst[]                           frame indices of the five lowest scene PSNRs, lowest first
  frames[].{frame_index,time,coverage,psnr,psnr_covered,ssim,previous_psnr,previous_ssim}   per frame scored)";

namespace {

using nlohmann::json;

void require_same(const cv::Mat& a, const cv::Mat& b, int type, const char* what) {
  if (a.size() != b.size() || a.type() != type || b.type() != CV_8UC3)
    throw Error(std::string("image agreement: ") + what + " differs in size or type from the frame");
}

cv::Mat luminance(const cv::Mat& rgb8) {
  cv::Mat grey, out;
  cv::cvtColor(rgb8, grey, cv::COLOR_RGB2GRAY);
  grey.convertTo(out, CV_32F);
  return out;
}

// Per-pixel SSIM map of two float images.
cv::Mat ssim_map(const cv::Mat& x, const cv::Mat& y) {
  constexpr double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  auto blur = [](const cv::Mat& m) {
    cv::Mat out;
    cv::GaussianBlur(m, out, cv::Size(11, 11), 1.5, 1.5, cv::BORDER_REFLECT);
    return out;
  };
  const cv::Mat mx = blur(x), my = blur(y);
  const cv::Mat sxx = blur(x.mul(x)) - mx.mul(mx), syy = blur(y.mul(y)) - my.mul(my), sxy = blur(x.mul(y)) - mx.mul(my);
  cv::Mat numerator = (2 * mx.mul(my) + c1).mul(2 * sxy + c2);
  cv::Mat denominator = (mx.mul(mx) + my.mul(my) + c1).mul(sxx + syy + c2);
  cv::Mat map;
  cv::divide(numerator, denominator, map);
  return map;
}

double mean_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

ImageAgreement image_agreement(const cv::Mat& drawn, const cv::Mat& covered, const cv::Mat& frame) {
  require_same(drawn, frame, CV_8UC3, "the drawn picture");
  require_same(covered, frame, CV_8UC1, "the covered mask");
  const int n = cv::countNonZero(covered);
  if (n == 0) throw Error("image agreement: no pixel is covered");
  cv::Mat picture(frame.size(), CV_8UC3, cv::mean(frame));
  drawn.copyTo(picture, covered);
  cv::Mat diff;
  cv::absdiff(picture, frame, diff);
  diff.convertTo(diff, CV_32FC3);
  const cv::Mat squared = diff.mul(diff);
  // An exact match is capped at 100 dB rather than infinity, so means stay finite.
  auto psnr = [](const cv::Scalar& sum, double values) {
    const double mse = (sum[0] + sum[1] + sum[2]) / values;
    return mse <= 0 ? 100.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
  };
  ImageAgreement out;
  out.psnr = psnr(cv::sum(squared), 3.0 * static_cast<double>(frame.total()));
  cv::Mat drawn_squared;
  squared.copyTo(drawn_squared, covered);
  out.psnr_covered = psnr(cv::sum(drawn_squared), 3.0 * n);
  out.ssim = cv::mean(ssim_map(luminance(picture), luminance(frame)))[0];
  return out;
}

void split_rendering(const cv::Mat& rgba, cv::Mat& rgb, cv::Mat& covered) {
  if (rgba.type() != CV_8UC4) throw Error("split_rendering: expected an RGBA8 image");
  rgb.create(rgba.size(), CV_8UC3);
  covered.create(rgba.size(), CV_8UC1);
  for (int y = 0; y < rgba.rows; ++y)
    for (int x = 0; x < rgba.cols; ++x) {
      const cv::Vec4b p = rgba.at<cv::Vec4b>(y, x);
      const int a = p[3];
      covered.at<uint8_t>(y, x) = a >= 128 ? 255 : 0;
      cv::Vec3b c(0, 0, 0);
      if (a > 0)
        for (int k = 0; k < 3; ++k) c[k] = static_cast<uint8_t>(std::min(255, (p[k] * 255 + a / 2) / a));
      rgb.at<cv::Vec3b>(y, x) = c;
    }
}

void summarise(PhotometricReport& r) {
  std::vector<double> coverage, psnr, psnr_covered, ssim, previous_psnr, previous_ssim, compared_psnr;
  std::vector<std::pair<double, int>> by_psnr;
  r.scored = r.empty = r.beats_previous = 0;
  for (const FrameAgreement& f : r.frames) {
    coverage.push_back(f.coverage);
    if (f.coverage < kMinFrameCoverage) {
      ++r.empty;
      continue;
    }
    ++r.scored;
    psnr.push_back(f.scene.psnr);
    psnr_covered.push_back(f.scene.psnr_covered);
    ssim.push_back(f.scene.ssim);
    by_psnr.emplace_back(f.scene.psnr, f.frame_index);
    if (f.has_previous) {
      previous_psnr.push_back(f.previous.psnr);
      previous_ssim.push_back(f.previous.ssim);
      compared_psnr.push_back(f.scene.psnr);
      if (f.scene.psnr > f.previous.psnr) ++r.beats_previous;
    }
  }
  r.mean_coverage = mean_of(coverage);
  r.mean_psnr = mean_of(psnr);
  r.mean_psnr_covered = mean_of(psnr_covered);
  r.mean_ssim = mean_of(ssim);
  r.median_psnr = 0;
  if (!psnr.empty()) {
    std::vector<double> sorted = psnr;
    std::sort(sorted.begin(), sorted.end());
    const size_t m = sorted.size() / 2;
    r.median_psnr = sorted.size() % 2 ? sorted[m] : 0.5 * (sorted[m - 1] + sorted[m]);
  }
  r.compared = static_cast<int>(previous_psnr.size());
  r.previous_mean_psnr = mean_of(previous_psnr);
  r.previous_mean_ssim = mean_of(previous_ssim);
  r.scene_mean_psnr_compared = mean_of(compared_psnr);
  std::sort(by_psnr.begin(), by_psnr.end());
  r.worst.clear();
  for (size_t i = 0; i < by_psnr.size() && i < 5; ++i) r.worst.push_back(by_psnr[i].second);
}

json photometric_report_json(const PhotometricReport& r) {
  json frames = json::array();
  for (const FrameAgreement& f : r.frames) {
    const bool scored = f.coverage >= kMinFrameCoverage;
    frames.push_back({{"frame_index", f.frame_index},
                      {"time", f.time},
                      {"coverage", f.coverage},
                      {"psnr", number_or_null(scored, f.scene.psnr)},
                      {"psnr_covered", number_or_null(scored, f.scene.psnr_covered)},
                      {"ssim", number_or_null(scored, f.scene.ssim)},
                      {"previous_psnr", number_or_null(scored && f.has_previous, f.previous.psnr)},
                      {"previous_ssim", number_or_null(scored && f.has_previous, f.previous.ssim)}});
  }
  return {{"mode", "photometric"},
          {"source", r.source},
          {"width", r.width},
          {"height", r.height},
          {"held_out", r.held_out},
          {"conventions",
           {{"drawing", "the scene at each observed frame's time through that frame's camera, at its size, as lfg4d render "
                        "--camera frame:K draws it (splats, sky points hidden, the sky map behind them, no overlays), over a transparent background"},
            {"covered", "drawn alpha >= 0.5; the colour is un-premultiplied there"},
            {"picture", "the drawn colour on covered pixels, the frame's mean colour elsewhere"},
            {"psnr", "the picture's RGB over the whole image, peak 255 (an exact match counts as 100 dB); psnr_covered: "
                     "over the covered pixels only"},
            {"ssim", "the picture's luminance, 11x11 Gaussian window sigma 1.5, K1 0.01, K2 0.03, mean over the image"},
            {"reference", "the previous observed frame's image as the picture of each frame"},
            {"empty", "frames covering under 1 % of the image are left out of the means"}}},
          {"frames_scored", r.scored},
          {"frames_empty", r.empty},
          {"mean_coverage", r.mean_coverage},
          {"scene",
           {{"mean_psnr", number_or_null(r.scored > 0, r.mean_psnr)},
            {"median_psnr", number_or_null(r.scored > 0, r.median_psnr)},
            {"mean_psnr_covered", number_or_null(r.scored > 0, r.mean_psnr_covered)},
            {"mean_ssim", number_or_null(r.scored > 0, r.mean_ssim)}}},
          {"reference",
           {{"frames", r.compared},
            {"mean_psnr", number_or_null(r.compared > 0, r.previous_mean_psnr)},
            {"mean_ssim", number_or_null(r.compared > 0, r.previous_mean_ssim)},
            {"scene_mean_psnr", number_or_null(r.compared > 0, r.scene_mean_psnr_compared)},
            {"scene_beats_previous", r.beats_previous}}},
          {"worst", r.worst},
          {"frames", frames}};
}

std::string photometric_report_table(const PhotometricReport& r) {
  std::ostringstream out;
  char line[256];
  out << "Photometric agreement of " << r.source << " with its " << (r.held_out ? "held-out" : "own") << " frames ("
      << r.width << "x" << r.height << ")\n";
  std::snprintf(line, sizeof line, "  frames scored %d, empty %d; mean coverage %.3f\n", r.scored, r.empty, r.mean_coverage);
  out << line;
  if (r.scored > 0) {
    std::snprintf(line, sizeof line,
                  "  scene through each camera:  PSNR mean %.2f dB, median %.2f dB (covered pixels only %.2f dB); SSIM "
                  "mean %.3f\n",
                  r.mean_psnr, r.median_psnr, r.mean_psnr_covered, r.mean_ssim);
    out << line;
  }
  if (r.compared > 0) {
    std::snprintf(line, sizeof line,
                  "  previous frame (reference): PSNR mean %.2f dB, SSIM mean %.3f over %d frames (scene %.2f dB there; "
                  "scene higher in %d)\n",
                  r.previous_mean_psnr, r.previous_mean_ssim, r.compared, r.scene_mean_psnr_compared, r.beats_previous);
    out << line;
  }
  if (!r.worst.empty()) {
    out << "  lowest PSNR at frames";
    for (int k : r.worst) out << " " << k;
    out << "\n";
  }
  out << (r.held_out ? "A novel-view score: the clouds hold nothing of the frames scored."
                     : "A consistency score: each frame's own points are in the scene (fuse --hold-out K scores unseen frames).")
      << " Compare settings or models on one clip.\n";
  return out.str();
}

}  // namespace lfg::metrics
