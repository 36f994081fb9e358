#include "recon/datasets/camvid.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "recon/error.h"
#include "recon/semantics.h"

namespace lfg::camvid {
namespace fs = std::filesystem;
namespace {

constexpr int kUnlabelled = 11;

uint8_t bit(SemanticClass c) { return static_cast<uint8_t>(1u << static_cast<int>(c)); }

// "0016E5_07959" -> ("0016E5", 7959); "0006R0_f00930" -> ("0006R0", 930).
bool parse_name(const std::string& stem, std::string& sequence, int& number) {
  const size_t cut = stem.rfind('_');
  if (cut == std::string::npos || cut == 0) return false;
  sequence = stem.substr(0, cut);
  std::string digits;
  for (char ch : stem.substr(cut + 1))
    if (std::isdigit(static_cast<unsigned char>(ch))) digits.push_back(ch);
  if (digits.empty() || digits.size() > 9) return false;
  number = std::stoi(digits);
  return true;
}

}  // namespace

uint8_t allowed_classes(int id) {
  switch (id) {
    case 0: return bit(SemanticClass::Sky);
    case 3: return bit(SemanticClass::Road);
    case 6: return bit(SemanticClass::TrafficLight) | bit(SemanticClass::TrafficSign);
    case 8: return bit(SemanticClass::Vehicle);
    case 9:   // pedestrian
    case 10:  // bicyclist
      return bit(SemanticClass::Person);
    case 1:   // building
    case 2:   // pole
    case 4:   // pavement
    case 5:   // tree
    case 7:   // fence
      return bit(SemanticClass::Background);
    default: return 0;  // unlabelled
  }
}

std::vector<Run> load_split(const fs::path& dir, const std::string& split) {
  const fs::path images = dir / split / "images", labels = dir / split / "labels";
  std::map<std::string, std::vector<Frame>> by_sequence;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(images, ec)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".jpg" && ext != ".png") continue;
    Frame f;
    if (!parse_name(e.path().stem().string(), f.sequence, f.number)) continue;
    f.image = e.path();
    f.label = labels / (e.path().stem().string() + ".png");
    if (!fs::exists(f.label)) throw file_error(f.image.string(), "has no label image " + f.label.string());
    by_sequence[f.sequence].push_back(f);
  }
  if (ec) throw file_error(images.string(), "cannot list the CamVid images: " + ec.message());
  std::vector<Run> runs;
  for (auto& [sequence, frames] : by_sequence) {
    std::sort(frames.begin(), frames.end(), [](const Frame& a, const Frame& b) { return a.number < b.number; });
    Run run;
    for (const Frame& f : frames) {
      const int step = run.frames.empty() ? 0 : f.number - run.frames.back().number;
      if (run.frames.size() >= 2 && step != run.step) {  // a gap or another rate: a new run
        runs.push_back(std::move(run));
        run = Run{};
      } else if (run.frames.size() == 1) {
        run.step = step;
      }
      run.frames.push_back(f);
    }
    if (run.frames.size() == 1) run.step = 30;  // a lone frame: CamVid's usual 1 Hz
    runs.push_back(std::move(run));
  }
  if (runs.empty()) throw file_error(images.string(), "holds no CamVid images (SEQUENCE_FRAME.jpg)");
  return runs;
}

cv::Mat read_allowed(const fs::path& label) {
  const cv::Mat ids = cv::imread(label.string(), cv::IMREAD_UNCHANGED);
  if (ids.empty()) throw file_error(label.string(), "cannot be read as an image");
  if (ids.type() != CV_8UC1 || ids.cols != kWidth || ids.rows != kHeight)
    throw file_error(label.string(), "is not a " + std::to_string(kWidth) + "x" + std::to_string(kHeight) +
                                         " 8-bit single-channel label image");
  cv::Mat allowed(ids.size(), CV_8U);
  for (int y = 0; y < ids.rows; ++y)
    for (int x = 0; x < ids.cols; ++x) {
      const int id = ids.at<uint8_t>(y, x);
      if (id > kUnlabelled) throw file_error(label.string(), "holds class id " + std::to_string(id) + " (CamVid has 0..11)");
      allowed.at<uint8_t>(y, x) = allowed_classes(id);
    }
  return allowed;
}

cv::Mat read_image(const fs::path& image) {
  cv::Mat bgr = cv::imread(image.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw file_error(image.string(), "cannot be read as an image");
  if (bgr.cols != kWidth || bgr.rows != kHeight)
    throw file_error(image.string(), "is " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + ", not " +
                                         std::to_string(kWidth) + "x" + std::to_string(kHeight));
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return rgb;
}

}  // namespace lfg::camvid
