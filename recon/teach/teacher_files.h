#pragma once
// Teacher files for `lfg4d train` ("data": {"source": "teacher_files"}) from a teacher's prediction:
// the teacher (pi3, or any checkpoint) ran with every frame of the student's window observed, so
// each of its windows holds the student's N observed and M future frames as the teacher saw them.
// One file per window: that window's frames only, with the semantics a segmenter adds (optional)
// and the motion pseudo-labels of recon/teach/motion_labels.h. The files are prediction .npz
// (recon/prediction_io.h), so every other command reads them too.
#include <filesystem>
#include <string>
#include <vector>

#include "recon/prediction.h"
#include "recon/teach/motion_labels.h"

namespace lfg::teach {

struct TeacherWindow {
  std::filesystem::path file;
  int frames = 0;
  MotionLabelReport motion;
};

// Throws lfg::Error naming `where`, the frame and the map when a value a student would learn from
// (points, pose, confidence, semantics, motion) is NaN or infinite: one such value makes every
// weight of the student NaN at its first step.
void check_teacher_finite(const std::vector<PredictedFrame>& frames, const std::string& where);

// Writes window `window` of `teacher` to `file` (written aside and renamed into place); refuses,
// naming the file, frames check_teacher_finite refuses.
// The frames carry the semantics the pipeline gave them (the segmenter's, `lfg4d teach --semantics`).
TeacherWindow write_teacher_window(const Prediction& teacher, int window, const MotionLabelOptions& motion,
                                   const std::filesystem::path& file);

}  // namespace lfg::teach
