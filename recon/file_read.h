#pragma once
// Reading a whole input file with the checks a hostile path needs: it must be a regular file (not
// /dev/zero, a FIFO or a folder, which would read forever or block), and a text file has a size cap.
// Each throws lfg::Error naming the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lfg {

// Throws unless PATH (after following links) is a regular file; returns its size in bytes.
uint64_t regular_file_size(const std::filesystem::path& path);

std::vector<uint8_t> read_file_bytes(const std::filesystem::path& path);

// A configuration or description file: refused when larger than max_bytes.
std::string read_text_file(const std::filesystem::path& path, uint64_t max_bytes = 64ull << 20);

}  // namespace lfg
