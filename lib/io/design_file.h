// Screw design files (TOML, schema in screws/README.md) to ScrewDesign.
#pragma once

#include <string>
#include <string_view>

#include "io/toml_reader.h"
#include "screws/design.h"

namespace screwdem {

/// Read a design from a TOML table (a whole design file, or a table of a scene
/// file). Every key is checked; errors name the file, line and key.
ScrewDesign read_design(TomlTable& table);

/// Read a design file. Throws Error naming the file, line and key for a
/// missing file, a syntax error, an unknown key or a bad value.
ScrewDesign read_design_file(const std::string& path);

/// Read a design from TOML text; `file` names it in error messages.
ScrewDesign read_design_text(std::string_view text, const std::string& file);

}  // namespace screwdem
