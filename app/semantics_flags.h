#pragma once
// `--semantics model|teacher` and `--teacher T.safetensors`, declared once for every command that runs
// the model over a clip (predict, run, batch, view, teach): where the observed frames' semantics come
// from (pipeline::Semantics), and the street segmenter's weights (default: the bundled ESPNetv2).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <string>

#include "pipeline/pipeline.h"
#include "recon/model/lazy_loaded.h"
#include "recon/model/street_segmenter.h"

namespace lfg::app {

std::filesystem::path teacher_path(const std::string& teacher);  // empty: the bundled teacher

struct SemanticsFlags {
  // The default, by measurement (docs/training.md, "The teacher's semantics"): CamVid val mIoU 0.433 with
  // the model's, and the highway's and KITTI's cars and trucks are found only by the teacher.
  std::string source = "teacher";
  std::string teacher;  // empty: the bundled teacher

  pipeline::Semantics semantics() const { return pipeline::parse_semantics(source); }
  std::filesystem::path teacher_path() const { return app::teacher_path(teacher); }
  // The teacher, loaded when a stage first asks for it (a model's own semantics never do).
  pipeline::LoadSegmenter loader() const;
};

void add_semantics_flags(CLI::App& cmd, SemanticsFlags& flags);
// `--teacher` alone (`lfg4d segment`).
void add_teacher_flag(CLI::App& cmd, std::string& teacher);

}  // namespace lfg::app
