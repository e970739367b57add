#include "field/netcdf_header_check.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/safe_io.hpp"

namespace auvplan::field {

namespace {

constexpr std::uint64_t max_name_length = 256;  // NC_MAX_NAME
constexpr std::uint64_t max_var_dims = 1024;     // NC_MAX_VAR_DIMS

struct NeedMore {};

// Big-endian reader over the header bytes; every count is checked against what
// is left before anything is sized from it.
class Cursor {
 public:
  Cursor(std::string_view bytes, std::uint64_t file_size, const std::string& path)
      : bytes_(bytes), file_size_(file_size), path_(path) {}

  [[noreturn]] void damaged(const std::string& what) const {
    throw InputError(path_ + ": damaged NetCDF header at byte " + std::to_string(pos_) + ": " + what);
  }
  std::uint64_t left_in_file() const { return file_size_ > pos_ ? file_size_ - pos_ : 0; }
  void need(std::uint64_t n, const char* what) {
    if (n > left_in_file()) {
      throw InputError(path_ + ": truncated or damaged NetCDF file: the header is cut short at byte " +
                       std::to_string(pos_) + " (" + what + " runs past the end of the file)");
    }
    if (pos_ + n > bytes_.size()) throw NeedMore{};
  }
  std::uint64_t get(int n, const char* what) {
    need(static_cast<std::uint64_t>(n), what);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 8) | static_cast<unsigned char>(bytes_[pos_ + static_cast<std::size_t>(i)]);
    pos_ += static_cast<std::uint64_t>(n);
    return v;
  }
  void skip(std::uint64_t n, const char* what) {
    need(n, what);
    pos_ += n;
  }
  [[nodiscard]] std::uint64_t pos() const { return pos_; }

 private:
  std::string_view bytes_;
  std::uint64_t file_size_;
  const std::string& path_;
  std::uint64_t pos_ = 0;
};

std::uint64_t type_size(std::uint64_t type, bool cdf5) {
  switch (type) {
    case 1: case 2: return 1;  // byte, char
    case 3: return 2;          // short
    case 4: case 5: return 4;  // int, float
    case 6: return 8;          // double
    default: break;
  }
  if (!cdf5) return 0;
  switch (type) {
    case 7: return 1;             // ubyte
    case 8: return 2;             // ushort
    case 9: return 4;             // uint
    case 10: case 11: return 8;   // int64, uint64
    default: return 0;
  }
}

std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

}  // namespace

HeaderCheck check_classic_header(std::string_view bytes, std::uint64_t file_size, const std::string& path) {
  if (bytes.size() < 4) return file_size < 4 || bytes.size() >= file_size ? HeaderCheck::not_classic : HeaderCheck::need_more;
  if (bytes.substr(0, 3) != "CDF") return HeaderCheck::not_classic;
  const int version = static_cast<unsigned char>(bytes[3]);
  if (version != 1 && version != 2 && version != 5) return HeaderCheck::not_classic;  // nc_open says what it is
  const bool cdf5 = version == 5;
  const int count_bytes = cdf5 ? 8 : 4;
  Cursor c(bytes, file_size, path);
  try {
    c.skip(4, "the magic number");
    const std::uint64_t numrecs = c.get(count_bytes, "the record count");
    (void)numrecs;
    const auto name = [&](const char* what) {
      const std::uint64_t n = c.get(count_bytes, what);
      if (n == 0 || n > max_name_length) c.damaged(std::string(what) + " of " + std::to_string(n) + " bytes");
      c.skip(pad4(n), what);
    };
    // A list: ABSENT (two zeros) or TAG and a count; each item needs at least
    // `min_item` bytes, so a count larger than the bytes left is damage.
    const auto list = [&](std::uint64_t tag, std::uint64_t min_item, const char* what) -> std::uint64_t {
      const std::uint64_t t = c.get(4, what);
      const std::uint64_t n = c.get(count_bytes, what);
      if (t == 0 && n == 0) return 0;
      if (t != tag) c.damaged(std::string(what) + ": tag " + std::to_string(t) + ", expected " + std::to_string(tag));
      if (n > c.left_in_file() / min_item) {
        c.damaged(std::string(what) + ": " + std::to_string(n) + " entries cannot fit in the " +
                  std::to_string(c.left_in_file()) + " bytes left");
      }
      return n;
    };
    const std::uint64_t cb = static_cast<std::uint64_t>(count_bytes);
    const std::uint64_t ndims = list(0x0A, 2 * cb + 4, "the dimension list");
    std::vector<std::uint64_t> dim_length;
    int unlimited = 0;
    for (std::uint64_t i = 0; i < ndims; ++i) {
      name("a dimension name");
      const std::uint64_t len = c.get(count_bytes, "a dimension length");
      if (len == 0 && ++unlimited > 1) c.damaged("more than one unlimited dimension");
      dim_length.push_back(len);
    }
    const auto attributes = [&](const char* what) {
      const std::uint64_t natts = list(0x0C, 2 * cb + 8, what);
      for (std::uint64_t i = 0; i < natts; ++i) {
        name("an attribute name");
        const std::uint64_t type = c.get(4, "an attribute type");
        const std::uint64_t size = type_size(type, cdf5);
        if (size == 0) c.damaged("attribute type " + std::to_string(type) + " is not a NetCDF type");
        const std::uint64_t nelems = c.get(count_bytes, "an attribute's value count");
        if (nelems > c.left_in_file() / size) {
          c.damaged("an attribute of " + std::to_string(nelems) + " values cannot fit in the " +
                    std::to_string(c.left_in_file()) + " bytes left");
        }
        c.skip(pad4(nelems * size), "an attribute's values");
      }
    };
    attributes("the global attribute list");
    const std::uint64_t nvars = list(0x0B, 3 * cb + 12, "the variable list");
    for (std::uint64_t i = 0; i < nvars; ++i) {
      name("a variable name");
      const std::uint64_t rank = c.get(count_bytes, "a variable's dimension count");
      if (rank > max_var_dims || rank > c.left_in_file() / cb) {
        c.damaged("a variable with " + std::to_string(rank) + " dimensions");
      }
      for (std::uint64_t d = 0; d < rank; ++d) {
        const std::uint64_t id = c.get(count_bytes, "a dimension id");
        if (id >= dim_length.size()) c.damaged("dimension id " + std::to_string(id) + " is not a dimension");
        if (d > 0 && dim_length[static_cast<std::size_t>(id)] == 0) {
          c.damaged("the unlimited dimension is not a variable's first");
        }
      }
      attributes("a variable's attribute list");
      const std::uint64_t type = c.get(4, "a variable type");
      if (type_size(type, cdf5) == 0) c.damaged("variable type " + std::to_string(type) + " is not a NetCDF type");
      (void)c.get(count_bytes, "a variable size");
      // The data offset drives no allocation; a file cut short is reported after
      // nc_open with the variable whose data is missing (File::check_classic_size).
      (void)c.get(version == 1 ? 4 : 8, "a variable offset");
    }
  } catch (const NeedMore&) {
    return HeaderCheck::need_more;
  }
  return HeaderCheck::ok;
}

void check_netcdf_before_open(const std::string& path) {
  const std::uint64_t size = check_regular_input_file(path, "NetCDF file");
  // Read the header's prefix, growing it only while the header goes on.
  std::uint64_t want = std::min<std::uint64_t>(size, std::uint64_t{1} << 20);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open the NetCDF file: " + std::strerror(errno));
  std::string bytes;
  try {
    for (;;) {
      while (bytes.size() < want) {
        char buffer[65536];
        const std::size_t chunk = static_cast<std::size_t>(std::min<std::uint64_t>(sizeof buffer, want - bytes.size()));
        const ssize_t n = ::read(fd, buffer, chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        bytes.append(buffer, static_cast<std::size_t>(n));
      }
      const HeaderCheck result = check_classic_header(bytes, size, path);
      if (result != HeaderCheck::need_more) break;
      if (bytes.size() < want || want >= size) {
        throw InputError(path + ": damaged NetCDF header: it runs past the bytes that could be read");
      }
      if (want >= max_netcdf_header_bytes) {
        throw InputError(path + ": the NetCDF header is larger than the limit of 64 MiB");
      }
      want = std::min({size, want * 4, max_netcdf_header_bytes});
    }
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

void check_declared_allocation(double elements, double element_bytes, const std::string& path,
                               const std::string& variable) {
  const double bytes = elements * element_bytes;
  if (!(bytes <= static_cast<double>(max_declared_array_bytes))) {
    char text[96];
    std::snprintf(text, sizeof text, "declares %.4g values (%.4g bytes)", elements, bytes);
    throw InputError(path + ": variable '" + variable + "' " + text +
                     ", more than the 4 GiB one array may take (a damaged file or a forecast to subset first)");
  }
}

}  // namespace auvplan::field
