#pragma once
// Checks for numeric options. CLI11's PositiveNumber and NonNegativeNumber let "nan" through (every
// comparison with NaN is false) and name their bound, DBL_MAX, in 309 digits; these refuse NaN and
// infinity and state the range the way a user would write it.
#include <CLI/CLI.hpp>

namespace lfg::app {

CLI::Validator positive_number();                      // finite, above 0
CLI::Validator non_negative_number();                  // finite, 0 or above
CLI::Validator number_in(double lowest, double highest);  // finite, in [lowest, highest]

}  // namespace lfg::app
