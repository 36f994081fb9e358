// The checks that an output path is none of a command's inputs.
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

// Whether `inner` is `outer` or lies below it, both resolved (links followed, "." and ".." gone).
bool within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i)
    if (i == inner.end() || *i != *o) return false;
  return true;
}

}  // namespace

void refuse_output_over_input(const std::string& out_option, const std::string& out,
                              const std::vector<std::pair<std::string, std::string>>& inputs) {
  for (const auto& [option, input] : inputs)
    if (!input.empty() && same_path(out, input))
      throw Error(out + ": " + out_option + " is the same path as " + option + "; writing it would destroy the input");
}

void refuse_output_folder_among_inputs(const std::string& out_option, const std::string& out,
                                       const std::vector<std::pair<std::string, std::string>>& inputs) {
  std::error_code ec;
  const fs::path written = fs::absolute(out, ec).lexically_normal(), folder = fs::weakly_canonical(written, ec);
  if (ec) throw UsageError(out_option + " " + out + " cannot be resolved: " + ec.message());
  for (const auto& [what, input] : inputs) {
    if (input.empty()) continue;
    // Both as resolved (a link to a clip is that clip) and as written (the link itself is an input
    // that an output folder of the same name would replace).
    const fs::path as_written = fs::absolute(input, ec).lexically_normal(), resolved = fs::weakly_canonical(as_written, ec);
    if (ec) continue;  // an input that cannot be resolved is refused by its reader
    const char* relation = folder == resolved || written == as_written                       ? "is"
                           : within(folder, resolved) || within(written, as_written)          ? "lies inside"
                           : within(resolved, folder) || within(as_written, written)          ? "holds"
                                                                                              : nullptr;
    if (relation)
      throw UsageError(out_option + " " + out + " " + relation + " " + what + " " + printable_excerpt(input, 240) +
                       "; the outputs must go to a folder apart from the inputs");
  }
}

}  // namespace lfg::app
