// The screw designs shipped in screws/designs, compiled in.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "screws/design.h"

namespace screwdem {

struct BuiltinDesign {
  std::string_view name;  ///< the file name without .toml: "A", "B", "C", ...
  std::string_view text;  ///< the design file
};

const std::vector<BuiltinDesign>& builtin_designs();

/// A design by built-in name ("A", "B", ...) or from a .toml file, relative
/// paths against `folder`. Throws Error listing the built-in names when
/// `spec` is neither.
ScrewDesign design_by_name_or_file(const std::string& spec, const std::string& folder = "");

}  // namespace screwdem
