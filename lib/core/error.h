// The exception types of screwdem: a message a user can act on.
#pragma once

#include <stdexcept>
#include <string>

namespace screwdem {

/// Thrown for bad input (files, keys, values), for an environment that
/// refuses (a file that cannot be written) and for runs that cannot go on.
/// The message names the file, key, line, particle or step involved and what
/// was expected.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A run that failed of itself, not through its input or environment: a
/// non-finite state, particles lost beyond the scene's limit. The command
/// line exits with status 3 for it (1 for any other Error).
class RunFailure : public Error {
 public:
  explicit RunFailure(const std::string& message) : Error(message) {}
};

}  // namespace screwdem
