// Strict parsers of the command line's option values: every value is finite,
// in its documented range (docs/cli.md), and a bad one is named with its option.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "auvplan/geometry.hpp"

namespace auvplan {

/// A whole text that is one finite decimal number; InputError naming `option`
/// and `what` ("a time") otherwise.
[[nodiscard]] double parse_option_number(const std::string& option, const std::string& text, const char* what);
/// "A,B": two finite numbers. Throws InputError naming `option`.
[[nodiscard]] Vec2 parse_option_pair(const std::string& option, const std::string& text);
/// "TOP:BOTTOM" in m with 0 <= TOP <= BOTTOM <= 11000. Throws InputError naming `option`.
[[nodiscard]] std::pair<double, double> parse_option_band(const std::string& option, const std::string& text);
/// A time in mission time units, finite and within +-1e12. Throws InputError naming `option`.
[[nodiscard]] double parse_option_time(const std::string& option, const std::string& text);
/// Checks times already parsed (CLI11 accepts nan and inf): finite, within +-1e12, at most 1000 of them.
void check_option_times(const std::string& option, const std::vector<double>& times);

}  // namespace auvplan
