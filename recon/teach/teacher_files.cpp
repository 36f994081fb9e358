#include "recon/teach/teacher_files.h"

#include "recon/error.h"
#include "recon/prediction_io.h"

namespace lfg::teach {

TeacherWindow write_teacher_window(const Prediction& teacher, int window, const AddSemantics& add_semantics,
                                   const MotionLabelOptions& motion, const std::filesystem::path& file) {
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
  if (add_semantics)
    for (PredictedFrame& f : out.frames) add_semantics(f);
  TeacherWindow written;
  written.motion = label_motion(out.frames, out.width, out.height, motion);
  save_prediction(out, file);
  written.file = file;
  written.frames = static_cast<int>(out.frames.size());
  return written;
}

}  // namespace lfg::teach
