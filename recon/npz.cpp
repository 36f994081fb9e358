#include "recon/npz.h"

#include <algorithm>
#include <memory>

#include "recon/atomic_file.h"
#include "recon/file_read.h"
#include "recon/half_float.h"
#include "recon/npy_header.h"
#include "recon/zip_archive.h"

namespace lfg {
namespace {

std::string shape_text(const std::vector<int64_t>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
  return s + ")";
}

// A dtype in the one spelling values() and the writer use: '|' for single bytes, '<' otherwise.
std::string canonical_dtype(const std::string& dtype, const std::string& where) {
  const size_t size = npy_item_size(dtype, where);
  return std::string(1, size == 1 ? '|' : '<') + dtype.substr(1);
}

}  // namespace

int64_t NpyArray::count() const {
  int64_t n = 1;
  for (auto d : shape)
    if (d < 0 || __builtin_mul_overflow(n, d, &n)) throw Error("array shape " + shape_text(shape) + " has no valid size");
  return n;
}

size_t NpyArray::item_size() const { return npy_item_size(dtype, "array"); }

template <class T>
std::vector<T> NpyArray::values() const {
  const int64_t n = count();
  std::vector<T> out(static_cast<size_t>(n));
  auto convert = [&](auto tag) {
    using S = decltype(tag);
    const S* src = reinterpret_cast<const S*>(data.data());
    for (int64_t i = 0; i < n; ++i) out[i] = static_cast<T>(src[i]);
  };
  if (dtype == "<f4") convert(float{});
  else if (dtype == "<f8") convert(double{});
  else if (dtype == "<i4") convert(int32_t{});
  else if (dtype == "<i8") convert(int64_t{});
  else if (dtype == "|u1" || dtype == "|b1") convert(uint8_t{});
  else if (dtype == "<u2") convert(uint16_t{});
  else if (dtype == "<i2") convert(int16_t{});
  else if (dtype == "|i1") convert(int8_t{});
  else if (dtype == "<u4") convert(uint32_t{});
  else if (dtype == "<u8") convert(uint64_t{});
  else if (dtype == "<f2") {
    const uint8_t* src = data.data();
    for (int64_t i = 0; i < n; ++i) out[i] = static_cast<T>(half_to_float(static_cast<uint16_t>(src[2 * i] | (src[2 * i + 1] << 8))));
  } else throw Error("array of dtype '" + printable_excerpt(dtype, 16) + "' cannot be converted to numbers");
  return out;
}
template std::vector<float> NpyArray::values<float>() const;
template std::vector<double> NpyArray::values<double>() const;
template std::vector<int32_t> NpyArray::values<int32_t>() const;
template std::vector<int64_t> NpyArray::values<int64_t>() const;
template std::vector<uint8_t> NpyArray::values<uint8_t>() const;
template std::vector<uint16_t> NpyArray::values<uint16_t>() const;

NpyArray npy_description(const uint8_t* bytes, size_t size, const std::string& where, size_t& data_at) {
  static const char magic[] = "\x93NUMPY";
  if (size < 10 || std::memcmp(bytes, magic, 6) != 0) throw file_error(where, "not a .npy array");
  const int major = bytes[6];
  size_t header_len = 0, offset = 0;
  if (major == 1) {
    header_len = bytes[8] | (bytes[9] << 8);
    offset = 10;
  } else if (major == 2 || major == 3) {
    if (size < 12) throw file_error(where, "truncated .npy header");
    header_len = bytes[8] | (bytes[9] << 8) | (bytes[10] << 16) | (size_t(bytes[11]) << 24);
    offset = 12;
  } else {
    throw file_error(where, "unsupported .npy version " + std::to_string(major));
  }
  if (header_len > size - offset) throw file_error(where, "truncated .npy header");
  const NpyHeader header =
      parse_npy_header(std::string(reinterpret_cast<const char*>(bytes + offset), header_len), where);
  if (header.fortran_order) throw file_error(where, "Fortran-order arrays are not supported");
  NpyArray a;
  a.dtype = canonical_dtype(header.dtype, where);
  a.shape = header.shape;
  data_at = offset + header_len;
  return a;
}

NpyArray parse_npy(const uint8_t* bytes, size_t size, const std::string& where) {
  size_t data_at = 0;
  NpyArray a = npy_description(bytes, size, where, data_at);
  // The element count, checked against the bytes present before anything is allocated.
  const size_t available = size - data_at, item = a.item_size();
  const bool empty = std::find(a.shape.begin(), a.shape.end(), 0) != a.shape.end();
  // A scalar (shape ()) is one element, and it too must be present.
  const auto truncated = [&] {
    return file_error(where, "array data is truncated: shape " + shape_text(a.shape) + " of " + a.dtype +
                                 " needs more than the " + std::to_string(available) + " bytes present");
  };
  uint64_t count = empty ? 0 : 1;
  if (!empty && available < item) throw truncated();
  for (size_t i = 0; i < a.shape.size() && !empty; ++i) {
    const uint64_t d = static_cast<uint64_t>(a.shape[i]);
    if (count > available / item / d) throw truncated();
    count *= d;
  }
  a.data.assign(bytes + data_at, bytes + data_at + count * item);
  return a;
}

NpyArray read_npy(const std::filesystem::path& path) {
  const auto bytes = read_file_bytes(path);
  return parse_npy(bytes.data(), bytes.size(), path.string());
}

std::string npy_header(const std::string& dtype, const std::vector<int64_t>& shape) {
  std::string dict = "{'descr': '" + dtype + "', 'fortran_order': False, 'shape': " + shape_text(shape) + ", }";
  // 10 fixed bytes + header, padded with spaces and a final newline to a multiple of 64.
  size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(dict.size() & 0xff));  // header length, 2 bytes little endian
  out.push_back(static_cast<char>(dict.size() >> 8));
  out += dict;
  return out;
}

std::string npy_bytes(const NpyArray& a) {
  std::string out = npy_header(a.dtype, a.shape);
  out.append(reinterpret_cast<const char*>(a.data.data()), a.data.size());
  return out;
}

NpzArchive read_npz(const std::filesystem::path& path) {
  NpzArchive out;
  const std::string where = path.string();
  read_zip(path, "an .npz archive", [&](const std::string& member, std::vector<uint8_t>&& raw) {
    std::string name = member;
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    out[name] = parse_npy(raw.data(), raw.size(), where + ":" + printable_excerpt(name));
  });
  return out;
}

void NpzWriter::add_member(Member member) {
  for (auto& m : members_)
    if (m.name == member.name) { m = std::move(member); return; }
  members_.push_back(std::move(member));
}

void NpzWriter::add(const std::string& name, NpyArray array) {
  auto held = std::make_shared<const NpyArray>(std::move(array));
  add_member({name, npy_header(held->dtype, held->shape), held->data.size(),
              [held](const ZipWriter::Sink& sink) { sink(held->data.data(), held->data.size()); }});
}

void NpzWriter::add_chunks(const std::string& name, const std::string& dtype, std::vector<int64_t> shape,
                           ZipWriter::Chunks data) {
  const NpyArray described{dtype, std::move(shape), {}};
  add_member({name, npy_header(described.dtype, described.shape),
              static_cast<uint64_t>(described.count()) * described.item_size(), std::move(data)});
}

void NpzWriter::add_string(const std::string& name, const std::string& text) {
  add(name, {static_cast<int64_t>(text.size())}, reinterpret_cast<const uint8_t*>(text.data()));
}

void NpzWriter::write(const std::filesystem::path& path, Zip64 zip64_mode) const {
  AtomicFile file(path);
  ZipWriter zip(file.stream(), zip64_mode == Zip64::Always ? ZipWriter::Zip64::Always : ZipWriter::Zip64::WhenNeeded);
  for (const Member& m : members_)
    zip.add(m.name + ".npy", m.header.size() + m.data_bytes, [&m](const ZipWriter::Sink& sink) {
      sink(m.header.data(), m.header.size());
      m.data(sink);
    });
  zip.finish();
  file.commit();
}

const NpyArray& npz_require(const NpzArchive& npz, const std::string& name, const std::string& file) {
  auto it = npz.find(name);
  if (it == npz.end()) throw file_error(file, "missing array '" + name + "'");
  return it->second;
}

void npz_check_shape(const NpyArray& a, const std::vector<int64_t>& shape, const std::string& name,
                     const std::string& file) {
  bool ok = a.shape.size() == shape.size();
  for (size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] < 0 || shape[i] == a.shape[i];
  if (!ok) {
    std::string want = "(";
    for (size_t i = 0; i < shape.size(); ++i) want += (shape[i] < 0 ? std::string("*") : std::to_string(shape[i])) + (i + 1 < shape.size() ? ", " : "");
    throw file_error(file, "array '" + name + "' has shape " + shape_text(a.shape) + ", expected " + want + ")");
  }
}

std::string npz_string(const NpyArray& a) { return std::string(a.data.begin(), a.data.end()); }

}  // namespace lfg
