#pragma once
// One output name per input path (`teach`'s teacher files, `segment`'s outputs): its stem, or with the
// input's position when two inputs share a stem.
#include <string>
#include <vector>

namespace lfg::app {

std::vector<std::string> unique_stems(const std::vector<std::string>& paths);

}  // namespace lfg::app
