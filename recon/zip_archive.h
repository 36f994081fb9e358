#pragma once
// ZIP archives of stored members, the container of NumPy's .npz (recon/npz.h) and PlayCanvas's
// .sog (splat/sog_file.h). The writer stores members (no compression: their bytes are already
// compressed or must stay memory-mappable) with CRC-32 and ZIP64 records where needed; the reader
// takes stored and deflated members and checks every size, offset and CRC against the file.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace lfg {

class ZipWriter {
 public:
  // ZIP64 records where a size or offset needs them, or everywhere with Always (so small files
  // exercise that form).
  enum class Zip64 { WhenNeeded, Always };
  explicit ZipWriter(std::ostream& out, Zip64 zip64 = Zip64::WhenNeeded) : out_(out), zip64_(zip64) {}
  // Appends one stored member.
  void add(const std::string& name, const void* data, size_t size);
  // Hands its bytes, in order, to the sink it is given.
  using Sink = std::function<void(const void* data, size_t size)>;
  using Chunks = std::function<void(const Sink& sink)>;
  // Appends one stored member of SIZE bytes that CHUNKS produces, called twice (once for the CRC the
  // header needs, once to write), so a member made of many buffers (a prediction's frames) is never
  // copied into one.
  void add(const std::string& name, uint64_t size, const Chunks& chunks);
  // Writes the central directory; the stream then holds a complete archive.
  void finish();

 private:
  std::ostream& out_;
  Zip64 zip64_;
  std::string central_;
  uint64_t offset_ = 0, members_ = 0;
};

// A member as the archive's directory places it in the file: checked to lie inside the file, to share
// no bytes with another member, and to be stored (method 0) or deflated (8).
struct ZipEntry {
  std::string name;
  int method = 0;
  uint32_t crc = 0;
  uint64_t data_at = 0, csize = 0, usize = 0;  // where its (compressed) bytes start; their sizes
};

// An archive open for reading: its directory, and bytes read from the file only when asked, so a
// reader holds the directory and what it asked for, never the whole file (a long clip's
// prediction.npz is gigabytes). Throws lfg::Error naming the file ("not KIND (...)" when it has no
// ZIP directory, e.g. KIND = "an .npz archive").
class ZipReader {
 public:
  ZipReader(const std::filesystem::path& path, const std::string& kind);
  const std::vector<ZipEntry>& members() const { return members_; }
  bool inside(uint64_t at, uint64_t n) const { return at <= size_ && n <= size_ - at; }  // no wrap-around
  // N bytes of the file from AT (a part of a stored member: not CRC-checked).
  std::vector<uint8_t> read(uint64_t at, uint64_t n);
  // A whole member's bytes, inflated and checked against its CRC-32.
  std::vector<uint8_t> bytes(const ZipEntry& member);

 private:
  std::string where_;
  uint64_t size_;
  std::ifstream in_;
  std::vector<ZipEntry> members_;
};

// Calls MEMBER with each member's name and bytes, in directory order. Throws lfg::Error naming PATH
// ("not KIND (...)" when there is no ZIP directory, e.g. KIND = "an .npz archive").
void read_zip(const std::filesystem::path& path, const std::string& kind,
              const std::function<void(const std::string& name, std::vector<uint8_t>&& bytes)>& member);

}  // namespace lfg
