#pragma once
// safetensors weights without LibTorch: a memory-mapped reader that validates everything against
// the file size before touching data (a malformed or hostile file gives lfg::Error, never a crash or
// a huge allocation), a strict key/shape check, and a writer.
//
// Layout: 8-byte little-endian header length n, n bytes of JSON {name: {dtype, shape, data_offsets:
// [begin, end]}, "__metadata__": {string: string}}, then raw little-endian data; offsets are relative
// to the end of the header.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "recon/half_float.h"  // the 16-bit conversions the reader and writer use

namespace lfg {

// I64 holds counters such as BatchNorm's num_batches_tracked in PyTorch state_dicts (read as float
// like the rest; exact up to 2^24).
enum class TensorDtype { F32, F16, BF16, I64 };
const char* dtype_name(TensorDtype dtype);  // "F32", "F16", "BF16", "I64"
size_t dtype_size(TensorDtype dtype);

using Shape = std::vector<int64_t>;
std::string shape_string(const Shape& shape);  // "[3, 64]"
int64_t shape_count(const Shape& shape);

struct TensorEntry {
  std::string name;
  TensorDtype dtype = TensorDtype::F32;
  Shape shape;
  size_t offset = 0;  // from the start of the file
  size_t bytes = 0;
  int64_t count() const { return shape_count(shape); }
};

class SafetensorsFile {
 public:
  // Maps the file and validates the header. Throws lfg::Error naming the file: "truncated file",
  // "header length N exceeds the file size", "not valid JSON", "unknown dtype 'X' of tensor T",
  // "data_offsets of T ...".
  static SafetensorsFile open(const std::filesystem::path& path);

  const std::string& path() const { return path_; }
  const std::vector<TensorEntry>& tensors() const { return tensors_; }  // in data order
  const TensorEntry* find(const std::string& name) const;
  const TensorEntry& at(const std::string& name) const;  // throws "missing tensor NAME"
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  uint64_t file_size() const;

  // The raw bytes of a tensor inside the mapping (valid while any copy of this object lives).
  const uint8_t* data(const TensorEntry& entry) const;
  // Converts a tensor to float32 into out[0 .. count).
  void read_float(const TensorEntry& entry, float* out) const;
  std::vector<float> read_float(const TensorEntry& entry) const;

  // The mapping itself, for zero-copy views that must keep it alive (it is private and writable:
  // writes through a view never reach the file).
  std::shared_ptr<void> mapping() const { return mapping_; }

  // A cheap fingerprint of the weights: header, size and a strided sample of the data. Two files
  // with different weights differ in it; it reads about 4 MB whatever the file size.
  std::string fingerprint() const;

 private:
  std::string path_;
  std::shared_ptr<void> mapping_;  // struct Mapping in the .cpp
  const uint8_t* base_ = nullptr;
  std::vector<TensorEntry> tensors_;
  std::map<std::string, size_t> index_;
  std::map<std::string, std::string> metadata_;
};

// Strict comparison of a file's tensors with the expected names and shapes. Throws one lfg::Error
// naming the file and listing, by name, every missing key, unexpected key and shape mismatch.
void check_tensor_set(const SafetensorsFile& file, const std::vector<std::pair<std::string, Shape>>& expected);

// Streams a file tensor by tensor, so a multi-gigabyte checkpoint is never held in memory: the
// header is written from the declared names/shapes, then fill(i, out) supplies tensor i's float32
// values (entries[i].count() of them), stored as the declared dtype (16-bit: rounded to nearest even).
// Written atomically; throws lfg::Error naming the path.
struct TensorDeclaration {
  std::string name;
  Shape shape;
  TensorDtype dtype = TensorDtype::F32;
};
void write_safetensors(const std::filesystem::path& path, const std::vector<TensorDeclaration>& tensors,
                       const std::map<std::string, std::string>& metadata,
                       const std::function<void(size_t index, float* out)>& fill);

// In-memory writer for small files (tests, trainer checkpoints of small models).
class SafetensorsWriter {
 public:
  void add(const std::string& name, const Shape& shape, const float* values, TensorDtype stored = TensorDtype::F32);
  void add(const std::string& name, const Shape& shape, const std::vector<float>& values,
           TensorDtype stored = TensorDtype::F32);
  void set_metadata(const std::string& key, const std::string& value) { metadata_[key] = value; }
  // Writes atomically (temporary file, then rename); throws lfg::Error naming the path.
  void write(const std::filesystem::path& path) const;

 private:
  std::vector<TensorDeclaration> declarations_;
  std::vector<std::vector<float>> values_;
  std::map<std::string, std::string> metadata_;
};

}  // namespace lfg
