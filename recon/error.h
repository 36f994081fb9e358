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

// Options or environment that make no sense together or alone, found after parsing (a command line
// parser cannot see them): the command line prints it as one line too, and exits 2.
class UsageError : public Error {
 public:
  using Error::Error;
};

// "PATH: what is wrong", the shape of every error about a file.
inline Error file_error(const std::string& path, const std::string& what) {
  return Error(path + ": " + what);
}

// Text taken from a file, made fit to quote in a one-line message: bytes outside printable ASCII
// become '?', and anything past max_chars is cut with "...". A hostile header must not put control
// characters (or a megabyte of them) on the user's terminal.
inline std::string printable_excerpt(const std::string& text, size_t max_chars = 60) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < max_chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out.push_back(c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?');
  }
  if (text.size() > max_chars) out += "...";
  return out;
}

}  // namespace lfg
