#pragma once
// How much an output takes on disk, for `lfg4d run`'s size report and the batch summary.
#include <cstdint>
#include <filesystem>
#include <string>

namespace lfg {

// Bytes of a file, or of every regular file under a folder (links not followed); 0 when absent.
uint64_t disk_bytes(const std::filesystem::path& path);

// "812 B", "17.6 MB", "6.75 GB" (decimal units, 3 significant digits).
std::string byte_text(uint64_t bytes);

}  // namespace lfg
