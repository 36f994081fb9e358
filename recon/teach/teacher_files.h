#pragma once
// Teacher files for `lfg4d train` ("data": {"source": "teacher_files"}) from a teacher's prediction:
// the teacher (pi3, or any checkpoint) ran with every frame of the student's window observed, so
// each of its windows holds the student's N observed and M future frames as the teacher saw them.
// One file per window: that window's frames only, with the semantics a segmenter adds (optional)
// and the motion pseudo-labels of recon/teach/motion_labels.h. The files are prediction .npz
// (recon/prediction_io.h), so every other command reads them too.
#include <filesystem>
#include <functional>

#include "recon/prediction.h"
#include "recon/teach/motion_labels.h"

namespace lfg::teach {

struct TeacherWindow {
  std::filesystem::path file;
  int frames = 0;
  MotionLabelReport motion;
};

// Sets a frame's semantics from its image (a segmenter); empty: keep the teacher's own, if any.
using AddSemantics = std::function<void(PredictedFrame&)>;

// Writes window `window` of `teacher` to `file` (written aside and renamed into place).
TeacherWindow write_teacher_window(const Prediction& teacher, int window, const AddSemantics& add_semantics,
                                   const MotionLabelOptions& motion, const std::filesystem::path& file);

}  // namespace lfg::teach
