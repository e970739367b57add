// The classic NetCDF header check that runs before nc_open, on arbitrary bytes.
// The first byte picks how much longer than the bytes the file claims to be, so
// both "damaged" and "need more bytes" paths are explored.
#include "field/netcdf_header_check.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint64_t extra = data[0] < 128 ? 0 : std::uint64_t{1} << (data[0] & 31u);
  const std::string bytes = auvplan::fuzz::text_of(data + 1, size - 1);
  auvplan::fuzz::expect_clean([&] {
    const auto result = auvplan::field::check_classic_header(bytes, bytes.size() + extra, "fuzz.nc");
    // Every byte is there: the check must decide.
    if (extra == 0 && result == auvplan::field::HeaderCheck::need_more) __builtin_trap();
  });
  return 0;
}
