#pragma once
// Shortest round-trip decimal text of numbers (std::to_chars), for text exports that must be both
// exact and fast for millions of values.
#include <charconv>
#include <string>

namespace lfg::splat {

template <class Number>
void append_number(std::string& out, Number value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace lfg::splat
