#pragma once
// NumPy .npy arrays and .npz archives, so predictions and ground truth move between lfg4d and
// Python (numpy.load). Writes stored (uncompressed) ZIP members with CRC-32 and ZIP64 when needed;
// reads stored and deflated members (numpy.savez and savez_compressed).
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "recon/error.h"
#include "recon/zip_archive.h"

namespace lfg {

// dtype codes as numpy writes them.
template <class T> constexpr const char* npy_dtype();
template <> constexpr const char* npy_dtype<float>() { return "<f4"; }
template <> constexpr const char* npy_dtype<double>() { return "<f8"; }
template <> constexpr const char* npy_dtype<int32_t>() { return "<i4"; }
template <> constexpr const char* npy_dtype<int64_t>() { return "<i8"; }
template <> constexpr const char* npy_dtype<uint8_t>() { return "|u1"; }
template <> constexpr const char* npy_dtype<uint16_t>() { return "<u2"; }
template <> constexpr const char* npy_dtype<bool>() { return "|b1"; }

struct NpyArray {
  std::string dtype;           // e.g. "<f4"
  std::vector<int64_t> shape;  // C order
  std::vector<uint8_t> data;   // raw little-endian bytes

  int64_t count() const;
  size_t item_size() const;
  template <class T> bool is() const { return dtype == npy_dtype<T>(); }
  // Copies the values out, converting any numeric dtype to T (so a float64 array from Python
  // still loads as float32).
  template <class T> std::vector<T> values() const;
};

NpyArray read_npy(const std::filesystem::path& path);
// An .npy array's bytes (a member of an archive); throws naming WHERE.
NpyArray parse_npy(const uint8_t* bytes, size_t size, const std::string& where);
// Its dtype and shape alone (no data) from its first SIZE bytes, which must hold the header, and where
// its data start (DATA_AT): for a reader that takes the data a part at a time.
NpyArray npy_description(const uint8_t* bytes, size_t size, const std::string& where, size_t& data_at);
std::string npy_header(const std::string& dtype, const std::vector<int64_t>& shape);  // what precedes the data
std::string npy_bytes(const NpyArray& array);

using NpzArchive = std::map<std::string, NpyArray>;
NpzArchive read_npz(const std::filesystem::path& path);

class NpzWriter {
 public:
  void add(const std::string& name, NpyArray array);
  template <class T>
  void add(const std::string& name, std::vector<int64_t> shape, const T* values) {
    NpyArray a{npy_dtype<T>(), std::move(shape), {}};
    a.data.resize(static_cast<size_t>(a.count()) * sizeof(T));
    if (!a.data.empty()) std::memcpy(a.data.data(), values, a.data.size());
    add(name, std::move(a));
  }
  template <class T>
  void add(const std::string& name, std::vector<int64_t> shape, const std::vector<T>& values) {
    add(name, std::move(shape), values.data());
  }
  void add_string(const std::string& name, const std::string& text);  // |u1 bytes (UTF-8)
  // An array of DTYPE and SHAPE whose bytes DATA hands over when the archive is written (twice: see
  // ZipWriter), so a prediction's maps go from its frames to the file without a stacked copy of the
  // clip. Whatever DATA reads must outlive write().
  void add_chunks(const std::string& name, const std::string& dtype, std::vector<int64_t> shape, ZipWriter::Chunks data);
  // Writes the archive atomically (temporary file, then rename). ZIP64 records are written where a
  // size or offset needs them, or everywhere with Zip64::Always (so small files exercise that form).
  enum class Zip64 { WhenNeeded, Always };
  void write(const std::filesystem::path& path, Zip64 zip64 = Zip64::WhenNeeded) const;

 private:
  struct Member {
    std::string name, header;  // header: npy_header of the array
    uint64_t data_bytes = 0;
    ZipWriter::Chunks data;
  };
  void add_member(Member member);
  std::vector<Member> members_;
};

// Helpers for readers of an archive: each throws lfg::Error naming the file and the array.
const NpyArray& npz_require(const NpzArchive& npz, const std::string& name, const std::string& file);
void npz_check_shape(const NpyArray& a, const std::vector<int64_t>& shape, const std::string& name,
                     const std::string& file);  // -1 in shape matches any size
std::string npz_string(const NpyArray& a);

}  // namespace lfg
