#include "app/depth_flags.h"

namespace lfg::app {

void add_depth_flag(CLI::App& cmd, DepthFlags& flags) {
  cmd.add_option("--depth", flags.source,
                 "The observed frames' depth: model (the model's own) or road (road pixels where their rays meet the "
                 "road plane, vehicles and people at the depth of the road under them; needs semantics; see "
                 "docs/street-student.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"model", "road"}));
}

}  // namespace lfg::app
