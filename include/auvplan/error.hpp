// Errors that cross the public API. Each carries a code that the command-line
// tool maps to its exit status (see docs/cli.md).
#pragma once

#include <stdexcept>
#include <string>

namespace auvplan {

enum class ErrorCode : int {
  internal = 1,        // a bug or an unexpected system failure
  invalid_input = 2,   // mission file, route file or command-line value is wrong
  // 3 is reserved for "no route", which is a planning status, never an exception.
  output_failed = 4,   // a result file could not be written
  worker_failed = 5,   // a parallel worker threw, died or timed out
  cancelled = 130,     // stopped on request (a progress hook threw Cancelled): as a shell reports SIGINT
};

/// Process exit code of the command-line tool for an error code.
constexpr int exit_code(ErrorCode code) noexcept { return static_cast<int>(code); }
/// Exit code for a successful plan and for a plan whose status is "no route".
inline constexpr int exit_code_ok = 0;
inline constexpr int exit_code_no_route = 3;

class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  [[nodiscard]] ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

/// Thrown for bad mission files, bad route files and bad option values.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(ErrorCode::invalid_input, message) {}
};

/// Thrown by a progress hook (search.hpp) to stop a plan; nothing is written.
class Cancelled : public Error {
 public:
  explicit Cancelled(const std::string& message = "cancelled") : Error(ErrorCode::cancelled, message) {}
};

}  // namespace auvplan
