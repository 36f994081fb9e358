#pragma once
// The header of a PLY file (the part up to end_header), parsed so readers can check what they get.
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace lfg::splat {

struct PlyProperty {
  std::string type;  // as written: float, uchar, int, ...; "list" for list properties
  std::string name;
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  std::string format;  // binary_little_endian, binary_big_endian or ascii
  std::vector<PlyElement> elements;
  size_t header_bytes = 0;  // offset of the first data byte

  const PlyElement* find(const std::string& element) const;
};

// Bytes of one value of a PLY scalar type (char/int8 ... double/float64); 0 when unknown.
size_t ply_type_size(const std::string& type);

// Reads and checks the header; throws lfg::Error naming PATH when it is not a PLY header.
PlyHeader read_ply_header(std::istream& in, const std::string& path);

}  // namespace lfg::splat
