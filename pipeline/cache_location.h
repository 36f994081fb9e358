#pragma once
// Where the per-window prediction cache of a clip lives when the user names none (the viewer's
// policy; `predict` and `run` put theirs beside their output): one folder per clip under a cache
// root, so reopening a clip reuses its finished windows and two clips never share one.
#include <filesystem>

namespace lfg::pipeline {

// The cache folder of CLIP under CACHE_ROOT: the clip's name and a hash of its absolute path.
std::filesystem::path predict_cache_dir(const std::filesystem::path& clip, const std::filesystem::path& cache_root);
// $XDG_CACHE_HOME/lfg4d/predict, else ~/.cache/lfg4d/predict, else the temporary folder's.
std::filesystem::path default_predict_cache_root();

}  // namespace lfg::pipeline
