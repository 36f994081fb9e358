#include "app/number_checks.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lfg::app {
namespace {

std::string written(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// `ok` decides on a finite value; `expected` completes "expected ...".
CLI::Validator finite_check(const std::function<bool(double)>& ok, const std::string& expected) {
  return CLI::Validator(
      [ok, expected](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || !ok(v))
          return "'" + CLI::detail::trim_copy(text).substr(0, 40) + "' is not " + expected;
        return std::string();
      },
      expected);
}

}  // namespace

CLI::Validator positive_number() {
  return finite_check([](double v) { return v > 0; }, "a number above 0");
}

CLI::Validator non_negative_number() {
  return finite_check([](double v) { return v >= 0; }, "a number of 0 or more");
}

CLI::Validator number_in(double lowest, double highest) {
  return finite_check([lowest, highest](double v) { return v >= lowest && v <= highest; },
                      "a number from " + written(lowest) + " to " + written(highest));
}

}  // namespace lfg::app
