#include "recon/npy_header.h"

#include "recon/error.h"

namespace lfg {
namespace {

// Largest dimension accepted; a real array's size is checked against the bytes present later.
constexpr int64_t kMaxDimension = int64_t(1) << 48;
constexpr size_t kMaxDimensions = 32;  // numpy's own limit (NPY_MAXDIMS)

class HeaderParser {
 public:
  HeaderParser(const std::string& text, const std::string& where) : s_(text), where_(where) {}

  NpyHeader parse() {
    NpyHeader h;
    bool have_descr = false, have_shape = false;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') break;
      const std::string key = quoted();
      expect(':');
      skip_space();
      if (key == "descr") {
        h.dtype = quoted();
        have_descr = true;
      } else if (key == "fortran_order") {
        h.fortran_order = boolean();
      } else if (key == "shape") {
        h.shape = tuple();
        have_shape = true;
      } else {
        fail("has an unknown key '" + printable_excerpt(key) + "'");
      }
      skip_space();
      if (peek() == ',') ++at_;
      else if (peek() != '}') fail("is not a Python dict");
    }
    if (!have_descr) fail("has no dtype ('descr')");
    if (!have_shape) fail("has no shape");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw file_error(where_, "npy header " + what); }
  char peek() const { return at_ < s_.size() ? s_[at_] : '\0'; }
  void skip_space() {
    while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t' || s_[at_] == '\n' || s_[at_] == '\r')) ++at_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) fail(std::string("is not a Python dict (expected '") + c + "')");
    ++at_;
  }
  std::string quoted() {
    skip_space();
    const char q = peek();
    if (q != '\'' && q != '"') fail("is not a Python dict (expected a quoted string)");
    const size_t end = s_.find(q, at_ + 1);
    if (end == std::string::npos) fail("has an unterminated string");
    std::string out = s_.substr(at_ + 1, end - at_ - 1);
    at_ = end + 1;
    return out;
  }
  bool boolean() {
    if (s_.compare(at_, 4, "True") == 0) return at_ += 4, true;
    if (s_.compare(at_, 5, "False") == 0) return at_ += 5, false;
    fail("fortran_order is neither True nor False");
  }
  std::vector<int64_t> tuple() {
    std::vector<int64_t> shape;
    expect('(');
    while (true) {
      skip_space();
      if (peek() == ')') break;
      if (peek() < '0' || peek() > '9') fail("shape holds something other than non-negative integers");
      int64_t v = 0;
      while (peek() >= '0' && peek() <= '9') {
        v = v * 10 + (peek() - '0');
        if (v > kMaxDimension) fail("shape has a dimension larger than 2^48");
        ++at_;
      }
      if (peek() == 'L') ++at_;  // Python 2 long literals
      if (shape.size() == kMaxDimensions) fail("shape has more than 32 dimensions");
      shape.push_back(v);
      skip_space();
      if (peek() == ',') ++at_;
      else if (peek() != ')') fail("shape is not a tuple of integers");
    }
    ++at_;
    return shape;
  }

  const std::string& s_;
  const std::string& where_;
  size_t at_ = 0;
};

}  // namespace

NpyHeader parse_npy_header(const std::string& text, const std::string& where) {
  return HeaderParser(text, where).parse();
}

size_t npy_item_size(const std::string& dtype, const std::string& where) {
  auto unsupported = [&]() { return file_error(where, "unsupported dtype '" + printable_excerpt(dtype, 16) + "'"); };
  if (dtype.size() != 3) throw unsupported();
  if (dtype[0] == '>') throw file_error(where, "big-endian dtype '" + dtype + "' is not supported");
  const char order = dtype[0], kind = dtype[1], digit = dtype[2];
  const size_t size = digit >= '1' && digit <= '8' ? static_cast<size_t>(digit - '0') : 0;
  const bool single_byte = size == 1;
  if (!(order == '<' || order == '=' || (order == '|' && single_byte))) throw unsupported();
  const bool ok = (kind == 'f' && (size == 2 || size == 4 || size == 8)) ||
                  ((kind == 'i' || kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8)) ||
                  (kind == 'b' && size == 1);
  if (!ok) throw unsupported();
  return size;
}

}  // namespace lfg
