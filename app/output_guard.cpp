// The check that an output path is none of a command's inputs.
#include <filesystem>
#include <system_error>

#include "app/commands.h"
#include "recon/error.h"

namespace lfg::app {
namespace fs = std::filesystem;

namespace {

// The same file or folder by any spelling, link or hard link.
bool same_path(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec) && !ec;
  const fs::path ca = fs::weakly_canonical(a, ec), cb = fs::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

}  // namespace

void refuse_output_over_input(const std::string& out_option, const std::string& out,
                              const std::vector<std::pair<std::string, std::string>>& inputs) {
  for (const auto& [option, input] : inputs)
    if (!input.empty() && same_path(out, input))
      throw Error(out + ": " + out_option + " is the same path as " + option + "; writing it would destroy the input");
}

}  // namespace lfg::app
