#pragma once
// One exception type for failures a user can act on. The message names the file and what is wrong;
// the command line prints it as one line and exits 1.
#include <stdexcept>
#include <string>

namespace lfg {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "PATH: what is wrong", the shape of every error about a file.
inline Error file_error(const std::string& path, const std::string& what) {
  return Error(path + ": " + what);
}

}  // namespace lfg
