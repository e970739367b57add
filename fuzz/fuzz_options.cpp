// The command line's value parsers: the first byte picks the parser, the rest
// is the option's text.
#include "auvplan/export.hpp"
#include "auvplan/geo.hpp"
#include "auvplan/option_values.hpp"
#include "auvplan/parallel.hpp"
#include "auvplan/planner.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text = auvplan::fuzz::text_of(data + 1, size - 1);
  auvplan::fuzz::expect_clean([&] {
    switch (data[0] % 9) {
      case 0: (void)auvplan::parse_option_pair("--from", text); break;
      case 1: (void)auvplan::parse_option_band("--band", text); break;
      case 2: (void)auvplan::parse_option_time("--at", text); break;
      case 3: {
        const auto window = auvplan::parse_departure_window(text);
        if (auvplan::departure_times(window).size() > 100000) __builtin_trap();
        break;
      }
      case 4: (void)auvplan::parse_idle_policy(text); break;
      case 5: (void)auvplan::parse_fault_injection(text); break;
      case 6: (void)auvplan::parse_export_request(text); break;
      case 7: (void)auvplan::parse_iso8601_utc(text, "--at"); break;
      default: (void)auvplan::parse_export_format(text); break;
    }
  });
  return 0;
}
