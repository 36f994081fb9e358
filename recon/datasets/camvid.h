#pragma once
// The CamVid street-scene dataset as SegNet distributes it (the layout of ../shared/data/camvid):
// SPLIT/images/SEQ_FRAME.jpg with SPLIT/labels/SEQ_FRAME.png, 320x240, one 8-bit class id per pixel
// in SegNet's 11-class table plus 11 = unlabelled. Frames of one sequence labelled at a steady step
// (every 30th video frame = 1 Hz, or every 2nd = 15 Hz in 0016E5's val part) form a run; a gap or a
// change of step starts a new run, so frames k and k+1 of a run are one step apart.
//
// LFG's 7 classes from CamVid's 11 (the class table):
//   Sky -> sky; Road -> road; Car -> vehicle; Pedestrian, Bicyclist -> person;
//   Building, Pole, Pavement, Tree, Fence -> background; Unlabelled -> no label;
//   SignSymbol -> traffic light OR traffic sign: CamVid does not say which, so the label allows
//   both (a partial label) and the loss and the score treat it so.
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace lfg::camvid {

struct Frame {
  std::filesystem::path image, label;
  std::string sequence;  // "0016E5"
  int number = 0;        // video frame number (30 fps)
};

struct Run {
  std::vector<Frame> frames;  // consecutive labelled frames, `step` video frames apart
  int step = 0;
  double hz() const { return 30.0 / step; }
};

// Runs of SPLIT ("train", "val") under `dir`, sequences in name order. Throws lfg::Error naming the
// folder when it has no images, and naming an image that has no label.
std::vector<Run> load_split(const std::filesystem::path& dir, const std::string& split);

// Bit c set: LFG class c is allowed at the pixel; 0: unlabelled.
uint8_t allowed_classes(int camvid_id);

inline constexpr int kWidth = 320, kHeight = 240;  // every image and label of this layout

// The label PNG as allowed-class masks (CV_8U, one mask per pixel). Throws lfg::Error naming the
// file when it cannot be read, is not kWidth x kHeight with one channel, or holds an id outside 0..11.
cv::Mat read_allowed(const std::filesystem::path& label);

// The frame as RGB8. Throws lfg::Error naming the file when unreadable or not kWidth x kHeight.
cv::Mat read_image(const std::filesystem::path& image);

}  // namespace lfg::camvid
