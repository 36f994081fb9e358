#pragma once
// Whether a JSON value is a whole number within [lo, hi]. Readers check this before get<int>():
// nlohmann converts a float such as 2e38 to int with undefined behaviour (found by fuzzing), and a
// huge unsigned value to a wrapped negative one.
#include <cstdint>
#include <nlohmann/json.hpp>

namespace lfg {

inline bool json_integer_in(const nlohmann::json& v, int64_t lo, int64_t hi) {
  if (!v.is_number_integer()) return false;
  if (v.is_number_unsigned()) return v.get<uint64_t>() <= static_cast<uint64_t>(INT64_MAX) && v.get<int64_t>() <= hi;
  return v.get<int64_t>() >= lo && v.get<int64_t>() <= hi;
}

}  // namespace lfg
