#include "app/semantics_flags.h"

#include "recon/bundled_model.h"

namespace lfg::app {

std::filesystem::path teacher_path(const std::string& teacher) {
  return teacher.empty() ? bundled_teacher_path() : std::filesystem::path(teacher);
}

void add_teacher_flag(CLI::App& cmd, std::string& teacher) {
  cmd.add_option("--teacher", teacher,
                 "Street segmenter weights (ESPNetv2 trained on Cityscapes, .safetensors with the authors' keys; "
                 "default: the bundled assets/teachers/espnetv2-s2.0-cityscapes.safetensors)")
      ->check(CLI::ExistingFile);
}

pipeline::LoadSegmenter SemanticsFlags::loader() const {
  auto lazy = std::make_shared<LazyLoaded<StreetSegmenter>>(teacher_path());
  return [lazy]() -> FrameSegmenter& { return lazy->get(); };
}

void add_semantics_flags(CLI::App& cmd, SemanticsFlags& flags) {
  cmd.add_option("--semantics", flags.source,
                 "The observed frames' semantics: teacher (the street segmenter, ESPNetv2 trained on Cityscapes, "
                 "on each frame) or model (the model's own head); predicted frames keep the model's")
      ->capture_default_str()
      ->check(CLI::IsMember({"teacher", "model"}));
  add_teacher_flag(cmd, flags.teacher);
}

}  // namespace lfg::app
