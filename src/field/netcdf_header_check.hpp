// Checks made before a NetCDF file reaches nc_open: a damaged classic header
// can make libnetcdf allocate gigabytes, so every count and size it declares is
// validated against the bytes that are really there (docs/netcdf.md).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace auvplan::field {

/// Largest array one declared size may make the reader allocate (bytes): 4 GiB.
inline constexpr std::uint64_t max_declared_array_bytes = std::uint64_t{4} << 30;

enum class HeaderCheck { ok, not_classic, need_more };

/// Validates a classic (CDF-1), 64-bit offset (CDF-2) or CDF-5 header held in
/// `bytes`, the first bytes of a file of `file_size` bytes: tags, counts, name
/// lengths, attribute sizes, types and dimension ids, each against the bytes
/// left. Returns not_classic for other formats (netCDF-4/HDF5), need_more when
/// `bytes` ends inside a header that fits in the file. Throws InputError naming
/// `path` and the damaged item.
HeaderCheck check_classic_header(std::string_view bytes, std::uint64_t file_size, const std::string& path);

/// Before nc_open: `path` is a regular file, and a classic header is sound.
void check_netcdf_before_open(const std::string& path);

/// Throws InputError "PATH: variable 'NAME' declares N values (B bytes), more
/// than the 4 GiB a single array may take" when `elements` values of
/// `element_bytes` each exceed max_declared_array_bytes.
void check_declared_allocation(double elements, double element_bytes, const std::string& path,
                               const std::string& variable);

}  // namespace auvplan::field
