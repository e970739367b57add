// The mission reader (parse_mission) on arbitrary bytes.
#include "auvplan/mission.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = auvplan::fuzz::text_of(data, size);
  auvplan::fuzz::expect_clean([&] { (void)auvplan::parse_mission(text, "fuzz.xml"); });
  return 0;
}
