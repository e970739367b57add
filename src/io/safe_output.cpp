// Output files: written all or nothing per run, through symlinks, and never by
// replacing a device or a FIFO (those are written directly).
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "auvplan/error.hpp"
#include "auvplan/io.hpp"
#include "auvplan/safe_io.hpp"

namespace auvplan {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw Error(ErrorCode::output_failed, path + ": " + problem);
}

std::string folder_of(const std::string& path) {
  const std::string parent = fs::path(path).parent_path().string();
  return parent.empty() ? std::string(".") : parent;
}

// Where a write to `path` lands: the end of its symlink chain (which may not
// exist yet: a dangling link creates its target).
struct Target {
  std::string path;    // the regular file to create or replace, or the path to open directly
  bool exists = false;
  bool direct = false; // a character device or FIFO: written in place
  mode_t mode = 0;
};

Target resolve(const std::string& path) {
  struct stat st {};
  Target t;
  if (::stat(path.c_str(), &st) == 0) {
    t.exists = true;
    t.mode = st.st_mode;
    if (S_ISDIR(st.st_mode)) fail(path, "is a folder, not a file");
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
      t.direct = true;
      t.path = path;  // opened as given (a /dev/fd/N link is no file path)
      return t;
    }
    if (!S_ISREG(st.st_mode)) fail(path, "is a block device or socket; refused as an output");
  } else if (errno != ENOENT) {
    fail(path, std::string("cannot be written: ") + std::strerror(errno));
  }
  // Follow the symlink chain by hand, so the temporary file goes beside the
  // real target and the rename replaces the target, not the link.
  std::string current = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat lst {};
    if (::lstat(current.c_str(), &lst) != 0 || !S_ISLNK(lst.st_mode)) {
      t.path = current;
      return t;
    }
    std::error_code ec;
    const fs::path link = fs::read_symlink(current, ec);
    if (ec) fail(path, "cannot read the symlink: " + ec.message());
    current = link.is_absolute() ? link.string() : (fs::path(current).parent_path() / link).string();
  }
  fail(path, "too many levels of symlinks");
}

void check_writable_folder(const std::string& folder, const std::string& path) {
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) fail(path, "the folder " + folder + " does not exist");
  if (!S_ISDIR(st.st_mode)) fail(path, folder + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0) fail(path, "the folder " + folder + " is not writable");
}

void write_all(int fd, const std::string& content, const std::string& path) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path, std::string("writing failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
}

// Folders from the outermost missing one to `folder` itself.
std::vector<std::string> missing_folders(const std::string& folder) {
  std::vector<std::string> missing;
  fs::path p = fs::path(folder).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec)) {
    missing.push_back(p.string());
    p = p.parent_path();
  }
  std::reverse(missing.begin(), missing.end());
  return missing;
}

}  // namespace

void check_output_file(const std::string& path) {
  if (path.empty()) throw Error(ErrorCode::output_failed, "an output path is empty");
  const Target t = resolve(path);
  if (t.direct) return;  // opened for writing at commit (a FIFO without a reader fails then, without blocking)
  check_writable_folder(folder_of(t.path), path);
}

void check_output_folder(const std::string& folder) {
  const std::string f = folder.empty() ? std::string(".") : folder;
  std::error_code ec;
  if (fs::exists(f, ec)) {
    check_writable_folder(f, f);
    return;
  }
  const std::vector<std::string> missing = missing_folders(f);
  const std::string parent = missing.empty() ? f : folder_of(missing.front());
  check_writable_folder(parent, f);
}

void OutputTransaction::add(std::string path, std::string content) {
  if (path.empty()) throw Error(ErrorCode::output_failed, "an output path is empty");
  const auto same = [&](const OutputFile& f) {
    return fs::path(f.path).lexically_normal() == fs::path(path).lexically_normal();
  };
  if (std::any_of(files_.begin(), files_.end(), same)) {
    throw InputError(path + ": named as the output of two files of one run");
  }
  files_.push_back({std::move(path), std::move(content)});
}

void OutputTransaction::add_folder(std::string folder) { folders_.push_back(std::move(folder)); }

void OutputTransaction::remove_after_commit(std::string path) { stale_.push_back(std::move(path)); }

std::vector<std::string> OutputTransaction::commit() {
  struct Staged {
    Target target;
    std::string temporary;
    bool placed = false;
  };
  std::vector<std::string> created_folders;
  std::vector<Staged> staged;
  const auto undo = [&]() {
    for (const Staged& s : staged) {
      if (!s.temporary.empty() && !s.placed) ::unlink(s.temporary.c_str());
      if (s.placed && !s.target.exists) ::unlink(s.target.path.c_str());
    }
    for (auto it = created_folders.rbegin(); it != created_folders.rend(); ++it) ::rmdir(it->c_str());
  };
  try {
    for (const std::string& folder : folders_) {
      for (const std::string& f : missing_folders(folder)) {
        if (::mkdir(f.c_str(), 0777) != 0 && errno != EEXIST) {
          fail(f, std::string("cannot create the folder: ") + std::strerror(errno));
        }
        created_folders.push_back(f);
      }
    }
    // Regular targets first go to temporary files beside them.
    static std::atomic<unsigned> counter{0};
    for (const OutputFile& f : files_) {
      Staged s;
      s.target = resolve(f.path);
      if (!s.target.direct) {
        const fs::path target(s.target.path);
        s.temporary = (target.parent_path() / ("." + target.filename().string() + ".tmp." +
                                               std::to_string(::getpid()) + "." + std::to_string(counter++)))
                          .string();
        const int fd = ::open(s.temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0) {
          s.temporary.clear();
          fail(f.path, std::string("cannot create the output file: ") + std::strerror(errno));
        }
        staged.push_back(s);
        try {
          if (s.target.exists) (void)::fchmod(fd, s.target.mode & 07777);  // keep the target's permissions
          write_all(fd, f.content, f.path);
        } catch (...) {
          ::close(fd);
          throw;
        }
        if (::close(fd) != 0) fail(f.path, std::string("writing failed: ") + std::strerror(errno));
      } else {
        staged.push_back(s);
      }
    }
    // Devices and FIFOs next: a full device fails here, before anything is replaced.
    for (std::size_t i = 0; i < files_.size(); ++i) {
      if (!staged[i].target.direct) continue;
      const std::string& path = files_[i].path;
      const int fd = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
      if (fd < 0) {
        fail(path, errno == ENXIO ? std::string("a FIFO with no reader")
                                  : std::string("cannot open for writing: ") + std::strerror(errno));
      }
      try {
        const int flags = ::fcntl(fd, F_GETFL);
        if (flags >= 0) (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
        write_all(fd, files_[i].content, path);
      } catch (...) {
        ::close(fd);
        throw;
      }
      if (::close(fd) != 0) fail(path, std::string("writing failed: ") + std::strerror(errno));
    }
    for (std::size_t i = 0; i < staged.size(); ++i) {
      Staged& s = staged[i];
      if (s.target.direct) continue;
      if (::rename(s.temporary.c_str(), s.target.path.c_str()) != 0) {
        fail(files_[i].path, std::string("cannot move the output file into place: ") + std::strerror(errno));
      }
      s.placed = true;
    }
  } catch (...) {
    undo();
    throw;
  }
  for (const std::string& p : stale_) ::unlink(p.c_str());
  std::vector<std::string> written;
  for (const OutputFile& f : files_) written.push_back(f.path);
  return written;
}

std::vector<std::string> stale_numbered_files(const std::string& folder, const std::string& prefix,
                                              const std::string& extension, const std::vector<std::string>& keep) {
  std::vector<std::string> stale;
  const std::string dir = folder.empty() ? std::string(".") : folder;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return stale;
  for (int k = 0; k <= 99; ++k) {
    const std::string name = prefix + (k < 10 ? "0" : "") + std::to_string(k) + extension;
    const std::string path = (fs::path(dir) / name).string();
    const bool kept = std::any_of(keep.begin(), keep.end(), [&](const std::string& p) {
      return fs::path(p).filename() == name;
    });
    if (kept || !fs::is_regular_file(fs::symlink_status(path, ec))) continue;
    std::string head;
    try {
      head = read_input_file(path, "earlier export", std::uint64_t{1} << 20);
    } catch (const Error&) {
      continue;
    }
    head = head.substr(0, 1024);
    if (head.find("written by auvplan") != std::string::npos) stale.push_back(path);
  }
  return stale;
}

void write_file_atomically(const std::string& path, const std::string& content) {
  OutputTransaction out;
  out.add(path, content);
  (void)out.commit();
}

}  // namespace auvplan
