// The [feeder] table of a scene file to a FeederSpec (feeder/feeder.h).
#pragma once

#include <string>

#include "dem/scene.h"
#include "feeder/feeder.h"
#include "io/toml_reader.h"

namespace screwdem {

/// Read the [feeder] table: every key typed and range-checked, names of
/// materials, the particle type and the screw design (a shipped name or a
/// design file relative to `folder`) resolved against `scene`, and the
/// feeder's cross-checks (feeder_problems) reported at their keys.
FeederSpec read_feeder_spec(TomlTable& feeder, const Scene& scene, const std::string& folder);

}  // namespace screwdem
