#include "recon/file_read.h"

#include <fstream>
#include <system_error>

#include "recon/error.h"

namespace lfg {
namespace fs = std::filesystem;

uint64_t regular_file_size(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw file_error(path.string(), "cannot open file (it does not exist)");
  if (!fs::is_regular_file(st)) throw file_error(path.string(), "not a regular file");
  const uint64_t size = fs::file_size(path, ec);
  if (ec) throw file_error(path.string(), "cannot read the file size: " + ec.message());
  return size;
}

std::vector<uint8_t> read_file_bytes(const fs::path& path) {
  const uint64_t size = regular_file_size(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw file_error(path.string(), "cannot open file");
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size)))
    throw file_error(path.string(), "read error (the file shrank while being read?)");
  return bytes;
}

std::string read_text_file(const fs::path& path, uint64_t max_bytes) {
  const uint64_t size = regular_file_size(path);
  if (size > max_bytes)
    throw file_error(path.string(), "is " + std::to_string(size) + " bytes, larger than the " +
                                        std::to_string(max_bytes) + " a description file may have");
  const auto bytes = read_file_bytes(path);
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace lfg
