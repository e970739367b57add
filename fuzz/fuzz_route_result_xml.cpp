// The result_xml route reader (parse_route, format from the extension .xml) on arbitrary bytes.
#include "auvplan/export.hpp"
#include "auvplan/io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = auvplan::fuzz::text_of(data, size);
  auvplan::fuzz::expect_clean([&] { (void)auvplan::parse_route(text, "fuzz.xml"); });
  auvplan::fuzz::expect_clean([&] { (void)auvplan::parse_result_xml(text, "fuzz.xml"); });
  return 0;
}
