#include "recon/model/safetensors.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "recon/atomic_file.h"
#include "recon/error.h"

namespace lfg {
namespace {

// A JSON header larger than this is not a weights file (the full LFG header is about 150 kB).
constexpr uint64_t kMaxHeaderBytes = 100ull << 20;

struct Mapping {
  void* address = MAP_FAILED;
  size_t size = 0;
  ~Mapping() {
    if (address != MAP_FAILED) munmap(address, size);
  }
};

bool parse_dtype(const std::string& text, TensorDtype& dtype) {
  if (text == "F32") dtype = TensorDtype::F32;
  else if (text == "F16") dtype = TensorDtype::F16;
  else if (text == "BF16") dtype = TensorDtype::BF16;
  else if (text == "I64") dtype = TensorDtype::I64;
  else return false;
  return true;
}

// Element count of a shape read from a hostile header, or false on overflow / negative sizes.
bool checked_count(const nlohmann::json& shape, Shape& out, uint64_t limit) {
  if (!shape.is_array()) return false;
  uint64_t count = 1;
  for (const auto& d : shape) {
    if (!d.is_number_integer() || d.get<int64_t>() < 0) return false;
    const uint64_t v = d.get<uint64_t>();
    if (v != 0 && count > limit / v) return false;
    count *= v;
    out.push_back(static_cast<int64_t>(v));
  }
  return true;
}

std::vector<uint8_t> encode(const float* values, size_t count, TensorDtype dtype) {
  std::vector<uint8_t> bytes(count * dtype_size(dtype));
  if (dtype == TensorDtype::F32) {
    if (count) std::memcpy(bytes.data(), values, bytes.size());
    return bytes;
  }
  if (dtype == TensorDtype::I64) {
    for (size_t i = 0; i < count; ++i) {
      const int64_t v = std::llround(values[i]);
      std::memcpy(bytes.data() + 8 * i, &v, 8);
    }
    return bytes;
  }
  auto* out = reinterpret_cast<uint16_t*>(bytes.data());
  for (size_t i = 0; i < count; ++i)
    out[i] = dtype == TensorDtype::F16 ? float_to_half(values[i]) : float_to_bfloat16(values[i]);
  return bytes;
}

}  // namespace

const char* dtype_name(TensorDtype dtype) {
  switch (dtype) {
    case TensorDtype::F32: return "F32";
    case TensorDtype::F16: return "F16";
    case TensorDtype::BF16: return "BF16";
    case TensorDtype::I64: return "I64";
  }
  return "?";
}

size_t dtype_size(TensorDtype dtype) {
  switch (dtype) {
    case TensorDtype::F32: return 4;
    case TensorDtype::I64: return 8;
    case TensorDtype::F16:
    case TensorDtype::BF16: return 2;
  }
  return 0;
}

std::string shape_string(const Shape& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

int64_t shape_count(const Shape& shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

SafetensorsFile SafetensorsFile::open(const std::filesystem::path& path) {
  SafetensorsFile file;
  file.path_ = path.string();
  const std::string& where = file.path_;
  const int fd = ::open(where.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw file_error(where, std::string("cannot open weights: ") + std::strerror(errno));
  struct stat st {};
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw file_error(where, "not a regular file");
  }
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size < 8) {
    ::close(fd);
    throw file_error(where, "truncated file: " + std::to_string(size) + " bytes, a safetensors file starts with an 8-byte header length");
  }
  auto mapping = std::make_shared<Mapping>();
  mapping->size = size;
  mapping->address = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (mapping->address == MAP_FAILED) throw file_error(where, std::string("cannot map weights: ") + std::strerror(errno));
  file.mapping_ = mapping;
  file.base_ = static_cast<const uint8_t*>(mapping->address);

  uint64_t header_len = 0;
  for (int i = 7; i >= 0; --i) header_len = (header_len << 8) | file.base_[i];
  if (header_len > size - 8)
    throw file_error(where, "header length " + std::to_string(header_len) + " exceeds the file size (" +
                                std::to_string(size) + " bytes): truncated or not a safetensors file");
  if (header_len > kMaxHeaderBytes)
    throw file_error(where, "header length " + std::to_string(header_len) + " is implausibly large");
  const uint64_t data_start = 8 + header_len, data_size = size - data_start;

  const auto header = nlohmann::json::parse(file.base_ + 8, file.base_ + data_start, nullptr, false);
  if (header.is_discarded() || !header.is_object()) throw file_error(where, "header is not valid JSON");

  for (const auto& [name, value] : header.items()) {
    if (name == "__metadata__") {
      if (!value.is_object()) throw file_error(where, "__metadata__ is not an object");
      for (const auto& [k, v] : value.items())
        file.metadata_[k] = v.is_string() ? v.get<std::string>() : v.dump();
      continue;
    }
    if (!value.is_object() || !value.contains("dtype") || !value.contains("shape") || !value.contains("data_offsets"))
      throw file_error(where, "tensor '" + name + "' lacks dtype, shape or data_offsets");
    TensorEntry entry;
    entry.name = name;
    const auto& dt = value["dtype"];
    if (!dt.is_string() || !parse_dtype(dt.get<std::string>(), entry.dtype))
      throw file_error(where, "unknown dtype '" + (dt.is_string() ? dt.get<std::string>() : dt.dump()) + "' of tensor '" +
                                  name + "' (supported: F32, F16, BF16, I64)");
    if (!checked_count(value["shape"], entry.shape, uint64_t(1) << 60))
      throw file_error(where, "tensor '" + name + "' has an invalid shape " + value["shape"].dump());
    const auto& off = value["data_offsets"];
    if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() || !off[1].is_number_unsigned())
      throw file_error(where, "tensor '" + name + "' has invalid data_offsets " + off.dump());
    const uint64_t begin = off[0].get<uint64_t>(), end = off[1].get<uint64_t>();
    if (begin > end) throw file_error(where, "data_offsets of '" + name + "' run backwards");
    if (end > data_size)
      throw file_error(where, "truncated file: data_offsets of '" + name + "' end at byte " + std::to_string(end) +
                                  " of the data, which has only " + std::to_string(data_size));
    const uint64_t expected = static_cast<uint64_t>(entry.count()) * dtype_size(entry.dtype);
    if (end - begin != expected)
      throw file_error(where, "tensor '" + name + "' holds " + std::to_string(end - begin) + " bytes, its shape " +
                                  shape_string(entry.shape) + " and dtype " + dtype_name(entry.dtype) + " need " +
                                  std::to_string(expected));
    entry.offset = static_cast<size_t>(data_start + begin);
    entry.bytes = static_cast<size_t>(expected);
    file.tensors_.push_back(std::move(entry));
  }
  std::sort(file.tensors_.begin(), file.tensors_.end(),
            [](const TensorEntry& a, const TensorEntry& b) { return a.offset < b.offset; });
  for (size_t i = 0; i < file.tensors_.size(); ++i) {
    if (i > 0) {
      const auto& prev = file.tensors_[i - 1];
      if (prev.offset + prev.bytes > file.tensors_[i].offset)
        throw file_error(where, "tensors '" + prev.name + "' and '" + file.tensors_[i].name + "' overlap");
    }
    file.index_[file.tensors_[i].name] = i;
  }
  return file;
}

const TensorEntry* SafetensorsFile::find(const std::string& name) const {
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : &tensors_[it->second];
}

const TensorEntry& SafetensorsFile::at(const std::string& name) const {
  if (const auto* e = find(name)) return *e;
  throw file_error(path_, "missing tensor '" + name + "'");
}

uint64_t SafetensorsFile::file_size() const { return static_cast<const Mapping*>(mapping_.get())->size; }

const uint8_t* SafetensorsFile::data(const TensorEntry& entry) const { return base_ + entry.offset; }

void SafetensorsFile::read_float(const TensorEntry& entry, float* out) const {
  const uint8_t* src = data(entry);
  const size_t n = static_cast<size_t>(entry.count());
  if (entry.dtype == TensorDtype::F32) {
    if (n) std::memcpy(out, src, n * 4);
    return;
  }
  if (entry.dtype == TensorDtype::I64) {
    for (size_t i = 0; i < n; ++i) {
      int64_t v;
      std::memcpy(&v, src + 8 * i, 8);
      out[i] = static_cast<float>(v);
    }
    return;
  }
  for (size_t i = 0; i < n; ++i) {
    uint16_t bits;
    std::memcpy(&bits, src + 2 * i, 2);
    out[i] = entry.dtype == TensorDtype::F16 ? half_to_float(bits) : bfloat16_to_float(bits);
  }
}

std::vector<float> SafetensorsFile::read_float(const TensorEntry& entry) const {
  std::vector<float> out(static_cast<size_t>(entry.count()));
  read_float(entry, out.data());
  return out;
}

std::string SafetensorsFile::fingerprint() const {
  // FNV-1a over the header and 4 kB of every 1/1024 of the file.
  uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  };
  const uint64_t size = file_size();
  const uint64_t data_start = tensors_.empty() ? size : tensors_.front().offset;
  mix(base_, static_cast<size_t>(std::min<uint64_t>(data_start, size)));
  const uint64_t step = std::max<uint64_t>(4096, size / 1024);
  for (uint64_t at = data_start; at < size; at += step) mix(base_ + at, static_cast<size_t>(std::min<uint64_t>(4096, size - at)));
  mix(base_ + (size - std::min<uint64_t>(size, 4096)), static_cast<size_t>(std::min<uint64_t>(size, 4096)));
  std::ostringstream s;
  s << std::hex << h << "-" << std::dec << size;
  return s.str();
}

void check_tensor_set(const SafetensorsFile& file, const std::vector<std::pair<std::string, Shape>>& expected) {
  std::vector<std::string> missing, mismatched, unexpected;
  std::map<std::string, bool> wanted;
  for (const auto& [name, shape] : expected) {
    wanted[name] = true;
    const auto* e = file.find(name);
    if (!e) missing.push_back(name);
    else if (e->shape != shape)
      mismatched.push_back(name + " is " + shape_string(e->shape) + ", expected " + shape_string(shape));
  }
  for (const auto& e : file.tensors())
    if (!wanted.count(e.name)) unexpected.push_back(e.name);
  if (missing.empty() && mismatched.empty() && unexpected.empty()) return;
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    const size_t shown = std::min<size_t>(v.size(), 20);
    for (size_t i = 0; i < shown; ++i) s += (i ? ", " : "") + v[i];
    if (v.size() > shown) s += ", ... (" + std::to_string(v.size() - shown) + " more)";
    return s;
  };
  std::string what = "weights do not match the architecture read from the checkpoint:";
  if (!missing.empty()) what += " missing keys: " + list(missing) + ";";
  if (!unexpected.empty()) what += " unexpected keys: " + list(unexpected) + ";";
  if (!mismatched.empty()) what += " shape mismatch: " + list(mismatched) + ";";
  what.pop_back();
  throw file_error(file.path(), what);
}

void write_safetensors(const std::filesystem::path& path, const std::vector<TensorDeclaration>& tensors,
                       const std::map<std::string, std::string>& metadata,
                       const std::function<void(size_t, float*)>& fill) {
  nlohmann::ordered_json header;
  if (!metadata.empty()) header["__metadata__"] = metadata;
  uint64_t offset = 0;
  for (const auto& t : tensors) {
    const uint64_t bytes = static_cast<uint64_t>(shape_count(t.shape)) * dtype_size(t.dtype);
    header[t.name] = {{"dtype", dtype_name(t.dtype)}, {"shape", t.shape}, {"data_offsets", {offset, offset + bytes}}};
    offset += bytes;
  }
  std::string text = header.dump();
  text.append((8 - text.size() % 8) % 8, ' ');  // data starts 8-byte aligned, as the reference writer does
  AtomicFile out(path);
  uint8_t len[8];
  for (int i = 0; i < 8; ++i) len[i] = static_cast<uint8_t>(static_cast<uint64_t>(text.size()) >> (8 * i));
  out.stream().write(reinterpret_cast<const char*>(len), 8);
  out.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  std::vector<float> values;
  for (size_t i = 0; i < tensors.size(); ++i) {
    values.assign(static_cast<size_t>(shape_count(tensors[i].shape)), 0.0f);
    fill(i, values.data());
    const auto bytes = encode(values.data(), values.size(), tensors[i].dtype);
    out.stream().write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  out.commit();
}

void SafetensorsWriter::add(const std::string& name, const Shape& shape, const float* values, TensorDtype stored) {
  declarations_.push_back({name, shape, stored});
  values_.emplace_back(values, values + shape_count(shape));
}

void SafetensorsWriter::add(const std::string& name, const Shape& shape, const std::vector<float>& values,
                            TensorDtype stored) {
  if (static_cast<int64_t>(values.size()) != shape_count(shape))
    throw Error("safetensors writer: tensor '" + name + "' has " + std::to_string(values.size()) +
                " values for shape " + shape_string(shape));
  add(name, shape, values.data(), stored);
}

void SafetensorsWriter::write(const std::filesystem::path& path) const {
  write_safetensors(path, declarations_, metadata_, [this](size_t i, float* out) {
    std::copy(values_[i].begin(), values_[i].end(), out);
  });
}

}  // namespace lfg
