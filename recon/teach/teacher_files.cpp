#include "recon/teach/teacher_files.h"

#include <algorithm>
#include <cmath>

#include "recon/error.h"
#include "recon/prediction_io.h"

namespace lfg::teach {

void check_teacher_finite(const std::vector<PredictedFrame>& frames, const std::string& where) {
  auto finite = [](const float* begin, const float* end) {
    return std::all_of(begin, end, [](float v) { return std::isfinite(v); });
  };
  for (size_t i = 0; i < frames.size(); ++i) {
    const PredictedFrame& f = frames[i];
    const std::pair<const char*, const std::vector<float>*> maps[] = {
        {"local points", &f.local_points}, {"world points", &f.world_points}, {"confidence", &f.confidence},
        {"semantics", &f.semantics},       {"motion", &f.motion}};
    const char* bad = finite(f.cam_to_world.data(), f.cam_to_world.data() + 16) ? nullptr : "camera pose";
    for (const auto& [name, map] : maps)
      if (!bad && !finite(map->data(), map->data() + map->size())) bad = name;
    if (bad)
      throw file_error(where, "frame " + std::to_string(i) + " has NaN or infinite " + bad +
                                  " (a teacher must give finite values to learn from)");
  }
}

TeacherWindow write_teacher_window(const Prediction& teacher, int window, const MotionLabelOptions& motion,
                                   const std::filesystem::path& file) {
  Prediction out;
  out.kind = teacher.kind;
  out.width = teacher.width;
  out.height = teacher.height;
  out.observed = teacher.observed;
  out.future = teacher.future;
  out.model = teacher.model;
  out.options = teacher.options;
  for (const PredictedFrame* f : teacher.window_frames(window)) {
    out.frames.push_back(*f);
    out.frames.back().window = 0;
  }
  if (out.frames.empty()) throw Error("write_teacher_window: the teacher has no window " + std::to_string(window));
  check_teacher_finite(out.frames, file.string());  // before the motion labels are lifted with these points
  TeacherWindow written;
  written.motion = label_motion(out.frames, out.width, out.height, motion);
  save_prediction(out, file);
  written.file = file;
  written.frames = static_cast<int>(out.frames.size());
  return written;
}

}  // namespace lfg::teach
