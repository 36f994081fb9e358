#pragma once
// The header of a .npy array: a Python dict literal such as
//   {'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }
// read by a small hand parser (no regex: a hostile 60,000-character dtype or 200,000-digit shape
// overflowed std::regex's recursion). Throws lfg::Error naming `where` on anything else.
#include <cstdint>
#include <string>
#include <vector>

namespace lfg {

struct NpyHeader {
  std::string dtype;
  bool fortran_order = false;
  std::vector<int64_t> shape;
};

NpyHeader parse_npy_header(const std::string& text, const std::string& where);

// Bytes per element of a dtype this reader supports (little-endian or single-byte f2/f4/f8, i1..i8,
// u1..u8, b1); throws naming `where` for any other.
size_t npy_item_size(const std::string& dtype, const std::string& where);

}  // namespace lfg
