// Shared by the libFuzzer targets: an input is text, and the only acceptable
// failure is auvplan's own Error (a clean exit 2 or 4 in the tool). Anything
// else escaping, a crash, a hang or a sanitizer report is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "auvplan/error.hpp"

namespace auvplan::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

template <class F>
void expect_clean(F&& f) {
  try {
    f();
  } catch (const auvplan::Error&) {
    // A clean, named rejection.
  }
}

}  // namespace auvplan::fuzz
