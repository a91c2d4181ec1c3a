// include/vcm/errors.h — the exception types that map onto the CLI's exit codes
// (conventions.md: 1 usage, 2 unreadable or invalid input, 3 output cannot be written, 4 internal).
#pragma once

#include <stdexcept>
#include <string>

namespace vcm {

/// Input that cannot be read or is invalid. The message names the file and, where known, the line
/// ("cloud.xyz:17: non-numeric token 'abc'"). Exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output that cannot be written (path, permissions, disk). Exit code 3.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped because its caller asked (Ctrl-C): nothing was written, nothing is left behind.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad parameter value (R <= 0, fewer than 4 points, ...) is std::invalid_argument whose message
// names the parameter. Exit code 1.

}  // namespace vcm
