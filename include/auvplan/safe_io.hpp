// Hostile-input and hostile-output safety: every file the tool reads is a
// regular file (or standard input) opened once and read within a size limit,
// and every run writes its outputs all or nothing, through symlinks and
// without ever replacing a device (docs/file-formats.md, docs/exports.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace auvplan {

/// Largest mission, route or result file read (bytes): 64 MiB.
inline constexpr std::uint64_t max_text_input_bytes = std::uint64_t{64} << 20;
/// Largest NetCDF header read before nc_open (bytes): 64 MiB.
inline constexpr std::uint64_t max_netcdf_header_bytes = std::uint64_t{64} << 20;

/// Reads the whole of `path`, a regular file of at most `max_bytes`, opened once
/// and never blocking on a FIFO; "-" reads standard input (up to the same limit)
/// when `allow_stdin`. `what` names the file in messages ("mission file").
/// Throws InputError naming the file.
[[nodiscard]] std::string read_input_file(const std::string& path, const std::string& what,
                                          std::uint64_t max_bytes = max_text_input_bytes, bool allow_stdin = false);

/// Checks that `path` names a regular file (for files a library opens itself,
/// such as NetCDF) and returns its size in bytes. Throws InputError.
std::uint64_t check_regular_input_file(const std::string& path, const std::string& what);

/// True when `text` is well-formed UTF-8 (no overlongs, no surrogates, <= U+10FFFF).
[[nodiscard]] bool is_valid_utf8(std::string_view text) noexcept;
/// `text` with every byte that is not part of valid UTF-8 shown as \xHH, for messages.
[[nodiscard]] std::string escape_invalid_utf8(std::string_view text);

/// One file to write: where and what.
struct OutputFile {
  std::string path;
  std::string content;
};

/// Checks, before any work is done, that a file can be written at `path`: its
/// folder exists and is writable; a symlink is followed to its target; an existing
/// target is a regular file, a character device or a FIFO with a reader (written
/// directly, never replaced). Throws Error(output_failed).
void check_output_file(const std::string& path);
/// Checks that `folder` is a writable folder or can be created (its nearest
/// existing parent is a writable folder). Throws Error(output_failed).
void check_output_folder(const std::string& folder);

/// The outputs of one run, written all or nothing by commit():
///  - a regular target (or a symlink's regular target, or a new file) is written to
///    a temporary file beside it and renamed over it, so a reader never sees half a file;
///  - a character device or FIFO is written directly (no rename);
///  - missing folders of folder exports are created;
///  - stale files of earlier exports are removed after everything else succeeded.
/// When anything fails, commit() removes its temporary files, the new files it
/// already put in place and the folders it created, and throws Error(output_failed).
class OutputTransaction {
 public:
  /// Adds a file. Throws InputError when the same target is added twice.
  void add(std::string path, std::string content);
  /// A folder that commit() creates (with missing parents) when absent.
  void add_folder(std::string folder);
  /// A file to remove once everything else is written (ignored when missing).
  void remove_after_commit(std::string path);
  /// Writes everything. Returns the paths written, in the order added.
  std::vector<std::string> commit();
  [[nodiscard]] const std::vector<OutputFile>& files() const noexcept { return files_; }
  [[nodiscard]] bool empty() const noexcept { return files_.empty() && stale_.empty(); }

 private:
  std::vector<OutputFile> files_;
  std::vector<std::string> folders_;
  std::vector<std::string> stale_;
};

/// Files PREFIXNN.EXT (NN two digits) in `folder` that an earlier auvplan export
/// wrote (their first lines say "written by auvplan") and that are not in `keep`:
/// the stale members of a goto or yo file family.
[[nodiscard]] std::vector<std::string> stale_numbered_files(const std::string& folder, const std::string& prefix,
                                                            const std::string& extension,
                                                            const std::vector<std::string>& keep);

}  // namespace auvplan
