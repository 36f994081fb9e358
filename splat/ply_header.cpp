#include "splat/ply_header.h"

#include <sstream>

#include "recon/error.h"

namespace lfg::splat {

const PlyElement* PlyHeader::find(const std::string& element) const {
  for (const auto& e : elements)
    if (e.name == element) return &e;
  return nullptr;
}

size_t ply_type_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

namespace {

// One header line without its newline; false at the end of the data, or when no newline ends the
// line (a header cut short). Lines are capped so a binary file that is no PLY is not read whole.
bool read_header_line(std::istream& in, std::string& line, const std::string& path) {
  constexpr size_t kMaxLineBytes = 4096;
  line.clear();
  for (int c = in.get(); c != EOF; c = in.get()) {
    if (c == '\n') return true;
    if (line.size() == kMaxLineBytes) throw file_error(path, "PLY header line longer than 4096 bytes: not a PLY header");
    line.push_back(static_cast<char>(c));
  }
  return false;
}

}  // namespace

PlyHeader read_ply_header(std::istream& in, const std::string& path) {
  constexpr size_t kMaxHeaderLines = 10000;  // a binary file that is no PLY must not be read line by line forever
  PlyHeader header;
  std::string line;
  if (!read_header_line(in, line, path) || (line != "ply" && line != "ply\r"))
    throw file_error(path, "not a PLY file (no 'ply' on the first line)");
  size_t bytes = line.size() + 1;
  for (size_t n = 0; n < kMaxHeaderLines; ++n) {
    if (!read_header_line(in, line, path))
      throw file_error(path, "PLY header has no end_header line ending in a newline (file truncated?)");
    bytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") {
      if (header.format.empty()) throw file_error(path, "PLY header has no format line");
      header.header_bytes = bytes;
      return header;
    }
    if (keyword == "format") {
      std::string version;
      words >> header.format >> version;
      if (header.format != "ascii" && header.format != "binary_little_endian" && header.format != "binary_big_endian")
        throw file_error(path, "unknown PLY format '" + printable_excerpt(header.format) + "'");
    } else if (keyword == "element") {
      PlyElement element;
      long long count = -1;
      words >> element.name >> count;
      if (element.name.empty() || count < 0) throw file_error(path, "bad PLY element line '" + printable_excerpt(line) + "'");
      element.count = static_cast<size_t>(count);
      header.elements.push_back(element);
    } else if (keyword == "property") {
      if (header.elements.empty()) throw file_error(path, "PLY property before any element");
      PlyProperty property;
      words >> property.type >> property.name;
      if (property.type == "list") {  // e.g. faces of a mesh: kept so readers can refuse them by name
        std::string count_type, item_type;
        words >> count_type >> item_type >> property.name;
        if (ply_type_size(count_type) == 0 || ply_type_size(item_type) == 0 || property.name.empty())
          throw file_error(path, "bad PLY property line '" + printable_excerpt(line) + "'");
      } else if (ply_type_size(property.type) == 0 || property.name.empty()) {
        throw file_error(path, "bad PLY property line '" + printable_excerpt(line) + "'");
      }
      header.elements.back().properties.push_back(property);
    } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
      throw file_error(path, "unexpected PLY header line '" + printable_excerpt(line) + "'");
    }
  }
  throw file_error(path, "PLY header has no end_header");
}

}  // namespace lfg::splat
