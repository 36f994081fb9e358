#include "app/device_option.h"

namespace lfg::app {

void add_device_option(CLI::App& cmd, std::string& device) {
  cmd.add_option("--device", device,
                 "Where the network runs: cpu, cuda (transformer trunk in bfloat16; needs a CUDA LibTorch build) or "
                 "auto (cuda when a GPU is visible, else cpu)")
      ->capture_default_str()
      ->check(CLI::IsMember({"cpu", "cuda", "auto"}));
}

}  // namespace lfg::app
