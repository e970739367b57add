// Input files are opened once, must be regular files (a FIFO or a device could
// block or never end) and are read within a size limit checked before reading.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "auvplan/error.hpp"
#include "auvplan/safe_io.hpp"

namespace auvplan {

namespace {

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string mib(std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const noexcept { return fd_; }

 private:
  int fd_;
};

// Reads at most max_bytes + 1 bytes, so a file that grows or a stream that
// never ends is caught at the limit.
std::string read_bounded(int fd, std::uint64_t max_bytes, std::uint64_t expected, const std::string& path,
                         const std::string& what) {
  std::string text;
  text.reserve(static_cast<std::size_t>(expected));
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path + ": cannot read the " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {
      throw InputError(path + ": the " + what + " is larger than the limit of " + mib(max_bytes));
    }
  }
  return text;
}

}  // namespace

std::string read_input_file(const std::string& path, const std::string& what, std::uint64_t max_bytes,
                            bool allow_stdin) {
  if (path.empty()) throw InputError("the " + what + " path is empty");
  if (path == "-" && allow_stdin) return read_bounded(STDIN_FILENO, max_bytes, 0, "<stdin>", what);
  // O_NONBLOCK: opening a FIFO without a writer returns at once (and is refused below).
  const Fd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) throw InputError(path + ": cannot open the " + what + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw InputError(path + ": cannot open the " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path + ": the " + what + " is " + kind_of(st.st_mode) + "; only regular files are read" +
                     (allow_stdin ? " (use - for standard input)" : ""));
  }
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > max_bytes) {
    throw InputError(path + ": the " + what + " has " + std::to_string(size) + " bytes, more than the limit of " +
                     mib(max_bytes));
  }
  return read_bounded(fd.get(), max_bytes, size, path, what);
}

std::uint64_t check_regular_input_file(const std::string& path, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot open the " + what + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path + ": the " + what + " is " + kind_of(st.st_mode) + "; only regular files are read");
  }
  return static_cast<std::uint64_t>(st.st_size);
}

bool is_valid_utf8(std::string_view text) noexcept {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
      cp = c & 0x1Fu;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      cp = c & 0x0Fu;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      cp = c & 0x07u;
    } else {
      return false;
    }
    if (i + len > n) return false;
    for (std::size_t k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0u) != 0x80u) return false;
      cp = (cp << 6) | (s[i + k] & 0x3Fu);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF)) {
      return false;
    }
    i += len;
  }
  return true;
}

std::string escape_invalid_utf8(std::string_view text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    // The longest valid sequence starting here (1..4 bytes), else one escaped byte.
    std::size_t take = 0;
    for (std::size_t len = 1; len <= 4 && i + len <= text.size(); ++len) {
      if (is_valid_utf8(text.substr(i, len))) {
        take = len;
        break;
      }
    }
    if (take > 0) {
      out.append(text.substr(i, take));
      i += take;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned char>(text[i]));
      out += hex;
      ++i;
    }
  }
  return out;
}

}  // namespace auvplan
