// `lfg4d segment`: the street-scene teacher (ESPNetv2 trained on Cityscapes, recon/model/street_segmenter.h)
// on images, videos or folders of frames. Per frame: a class map of LFG's 7 classes, a colour overlay
// and, with --logits, the raw 20 Cityscapes logits. With --camvid it scores the teacher on CamVid val.
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/clip_flags.h"
#include "app/commands.h"
#include "app/unique_stems.h"
#include "app/number_checks.h"
#include "app/semantics_flags.h"
#include "app/segment_camvid.h"
#include "recon/atomic_file.h"
#include "recon/bundled_model.h"
#include "recon/clip.h"
#include "recon/error.h"
#include "recon/metrics/evaluate.h"
#include "recon/model/runtime_info.h"
#include "recon/model/street_segmenter.h"
#include "recon/npz.h"
#include "recon/semantics.h"
#include "render/color_maps.h"
#include "recon/png_file.h"

namespace lfg::app {
namespace {
namespace fs = std::filesystem;

// 448x256: the whole frame at about the student's planned input (a multiple of 16 near 16:9, the
// highway clip's aspect); the speed figure is for it. Frames of another aspect are squashed
// to it; --size takes any multiple of 16 (CamVid's reference figure: 640x480).
constexpr const char* kDefaultSize = "448x256";
constexpr const char* kCamvidSize = "640x480";

struct SegmentCommand {
  std::string teacher, out, size, camvid;
  std::vector<std::string> inputs;
  bool logits = false;
  int threads = 0;
  ClipFlags clip;  // --hz, --fps, --max-frames; a clip is decoded whole into memory, as in run and view
};

InputSize segment_size(const std::string& text) {
  const Size s = parse_size(text, "--size");
  if (s.width % 16 || s.height % 16)
    throw CLI::ValidationError("--size", "'" + text + "' is not a multiple of 16 in both axes (ESPNetv2 halves it four times)");
  return {s.width, s.height};
}

// The frames of an input: an image file is one frame; anything else is a clip (every frame of a video
// or of a folder of frames, numbered by source frame).
struct Frames {
  std::vector<cv::Mat> rgb;
  std::vector<int> index;
  bool single_image = false;
};

Frames read_frames(const std::string& input, ClipOptions options) {
  Frames f;
  if (fs::is_regular_file(input) && is_frame_image(input)) {
    const cv::Mat bgr = cv::imread(input, cv::IMREAD_COLOR);
    if (bgr.empty()) throw file_error(input, "cannot be read as an image");
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    f.rgb.push_back(rgb);
    f.index.push_back(0);
    f.single_image = true;
    return f;
  }
  // A folder's rate only matters with --hz: assume the default without load_clip's warning.
  if (fs::is_directory(input) && options.fps <= 0) options.fps = kDefaultFolderFps;
  Clip clip = load_clip(input, options);
  f.rgb = std::move(clip.frames);
  f.index = std::move(clip.frame_index);
  return f;
}

// The frame with each pixel's class colour blended in at one half.
cv::Mat overlay(const cv::Mat& rgb, const cv::Mat& classes) {
  cv::Mat out(rgb.size(), CV_8UC3);
  for (int y = 0; y < rgb.rows; ++y)
    for (int x = 0; x < rgb.cols; ++x) {
      const render::Rgb8 c = render::class_color(classes.at<uint8_t>(y, x));
      const cv::Vec3b& p = rgb.at<cv::Vec3b>(y, x);
      cv::Vec3b& o = out.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) o[k] = static_cast<uint8_t>((p[k] + c[static_cast<size_t>(k)] + 1) / 2);
    }
  return out;
}

void write_outputs(const fs::path& stem, const cv::Mat& rgb, const StreetSegmentation& s, bool logits) {
  write_png(stem.string() + ".classes.png", s.classes);
  write_png(stem.string() + ".overlay.png", overlay(rgb, s.classes));
  if (!logits) return;
  NpyArray a{npy_dtype<float>(), {1, kCityscapesClasses, s.height, s.width}, {}};
  a.data.resize(s.logits.size() * sizeof(float));
  std::memcpy(a.data.data(), s.logits.data(), a.data.size());
  write_file_atomic(stem.string() + ".logits.npy", npy_bytes(a));
}

void run_camvid(const SegmentCommand& opt, const StreetSegmenter& segmenter) {
  const InputSize size = segment_size(opt.size.empty() ? kCamvidSize : opt.size);
  const nlohmann::json j = validate_camvid_segmenter(segmenter, size, opt.camvid);
  if (!opt.out.empty()) {
    ensure_writable_dir(opt.out);
    write_file_atomic(fs::path(opt.out) / "camvid.json", j.dump(1) + "\n");
  }
  const nlohmann::json& s = j["segmentation"];
  std::cout << "CamVid val: " << j["frames"].get<int>() << " frames (" << opt.camvid << ") at " << size.width << "x"
            << size.height << ", class maps at 320x240; light and sign as one class; unlabelled pixels skipped\n"
            << "  mIoU (6 classes)      " << metrics::cell(s, "/miou") << "\n";
  for (int k = 0; k < kNumClasses; ++k) {
    if (k == static_cast<int>(SemanticClass::TrafficSign)) continue;  // merged into light-or-sign
    const std::string name = k == static_cast<int>(SemanticClass::TrafficLight) ? "light or sign" : kClassNames[k];
    std::cout << "  IoU " << name << std::string(18 - name.size(), ' ') << metrics::cell(s, std::string("/iou/") + kClassNames[k])
              << "\n";
  }
  std::cout << "  pixel accuracy        " << metrics::cell(s, "/pa") << "\n";
}

void run_segment(const SegmentCommand& opt) {
  const fs::path teacher = teacher_path(opt.teacher);
  if (opt.inputs.empty() == opt.camvid.empty())
    throw CLI::ValidationError("segment", "give images or clips, or --camvid DIR (not both)");
  if (opt.camvid.empty() && opt.out.empty()) throw CLI::RequiredError("--out");
  std::vector<std::pair<std::string, std::string>> inputs{{"--teacher", teacher.string()}, {"--camvid", opt.camvid}};
  for (const std::string& i : opt.inputs) inputs.push_back({"input", i});
  if (!opt.out.empty()) refuse_output_over_input("--out", opt.out, inputs);
  const InputSize size = segment_size(opt.size.empty() ? kDefaultSize : opt.size);  // usage errors before any work
  configure_torch_cpu(opt.threads);
  const StreetSegmenter segmenter = StreetSegmenter::load(teacher);
  if (!opt.camvid.empty()) {
    run_camvid(opt, segmenter);
    return;
  }

  ensure_writable_dir(opt.out);
  const std::vector<std::string> stems = unique_stems(opt.inputs);
  int frames = 0;
  double seconds = 0;
  for (size_t i = 0; i < opt.inputs.size(); ++i) {
    const Frames input = read_frames(opt.inputs[i], opt.clip.clip_options());
    fs::path dir = opt.out;
    if (!input.single_image) {
      dir /= stems[i];
      ensure_writable_dir(dir);
    }
    for (size_t f = 0; f < input.rgb.size(); ++f) {
      const auto start = std::chrono::steady_clock::now();
      const StreetSegmentation s = segmenter.segment(input.rgb[f], size);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char name[16];
      std::snprintf(name, sizeof name, "%06d", input.index[f]);
      write_outputs(dir / (input.single_image ? stems[i] : std::string(name)), input.rgb[f], s, opt.logits);
      ++frames;
    }
    spdlog::info("{}: {} frame{} segmented", opt.inputs[i], input.rgb.size(), input.rgb.size() == 1 ? "" : "s");
  }
  std::printf("wrote %d class map%s to %s (network input %dx%d, %.1f ms a frame)\n", frames, frames == 1 ? "" : "s",
              opt.out.c_str(), size.width, size.height, frames ? 1000.0 * seconds / frames : 0.0);
}

}  // namespace

void add_segment(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "segment", "Street-scene semantics with the bundled teacher (ESPNetv2, Cityscapes): LFG class maps and overlays");
  auto opt = std::make_shared<SegmentCommand>();
  cmd->add_option("inputs", opt->inputs, "Images (.png, .jpg, .jpeg, .bmp), videos or folders of frames");
  add_teacher_flag(*cmd, opt->teacher);
  cmd->add_option("--out", opt->out, "Folder for the outputs (with --camvid: for camvid.json, optional)");
  cmd->add_option("--size", opt->size,
                  std::string("Network input WxH, multiples of 16; the whole frame is resized to it (default ") +
                      kDefaultSize + ", with --camvid " + kCamvidSize + ")");
  cmd->add_flag("--logits", opt->logits, "Also write the raw 20 Cityscapes logits at the network size as .npy");
  add_sampling_flags(*cmd, opt->clip);
  cmd->add_option("--threads", opt->threads, "LibTorch threads (0 = all cores)")->capture_default_str()->check(non_negative_number());
  cmd->add_option("--camvid", opt->camvid,
                  "Score the teacher on CamVid's val split under this folder (../shared/data/camvid) instead")
      ->check(CLI::ExistingDirectory);
  cmd->footer(
      "Per image NAME: OUT/NAME.classes.png (8-bit, LFG class ids 0..6: road, vehicle, person, traffic light,\n"
      "traffic sign, sky, background), OUT/NAME.overlay.png (the frame with the class colours) and with --logits\n"
      "OUT/NAME.logits.npy (float32 [1, 20, H, W], Cityscapes trainIds, at the network size). A video or folder\n"
      "of frames NAME gets OUT/NAME/FRAME.* per frame (FRAME: the source frame index, 6 digits). Class maps and\n"
      "overlays have the frame's size: the logits are resized back bilinearly before the argmax. Cityscapes'\n"
      "19 classes map to LFG's as docs/segment.md tabulates.");
  cmd->callback([opt] { run_segment(*opt); });
}

}  // namespace lfg::app
