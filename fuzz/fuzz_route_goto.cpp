// The goto route reader (parse_route, format from the extension .ma) on arbitrary bytes.
#include "auvplan/export.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = auvplan::fuzz::text_of(data, size);
  auvplan::fuzz::expect_clean([&] { (void)auvplan::parse_route(text, "fuzz.ma"); });
  return 0;
}
