// Wall shapes named in a scene file ([[walls]] shape = "...").
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "geometry/shape.h"
#include "io/toml_reader.h"

namespace screwdem {

/// The parts of one wall read from its table: `shape` picks the kind and
/// the keys that follow. Part names go to `names`. Relative file paths are
/// resolved against `folder`.
std::vector<std::shared_ptr<const Shape>> read_wall_shape(TomlTable& wall, const std::string& folder,
                                                          std::vector<std::string>& names);

}  // namespace screwdem
