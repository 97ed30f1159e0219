// The [measure] table of a scene file.
#pragma once

#include "feeder/measure_spec.h"
#include "io/toml_reader.h"

namespace screwdem {

/// Read [measure]: flowrate windows and regime times, study boxes by name
/// and custom boxes, drive torque, blade tips, force network, velocity field.
MeasureSpec read_measure_spec(TomlTable& table);

}  // namespace screwdem
