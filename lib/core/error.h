// The one exception type of screwdem: a message a user can act on.
#pragma once

#include <stdexcept>
#include <string>

namespace screwdem {

/// Thrown for bad input (files, keys, values) and for runs that cannot go on
/// (NaN state, particles escaping). The message names the file, key, line,
/// particle or step involved and what was expected.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace screwdem
