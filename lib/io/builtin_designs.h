// The screw designs shipped in screws/designs, compiled in.
#pragma once

#include <string_view>
#include <vector>

namespace screwdem {

struct BuiltinDesign {
  std::string_view name;  ///< the file name without .toml: "A", "B", "C", ...
  std::string_view text;  ///< the design file
};

const std::vector<BuiltinDesign>& builtin_designs();

}  // namespace screwdem
