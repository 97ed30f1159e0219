// The [measure] table of a scene file.
#pragma once

#include "feeder/measure_spec.h"
#include "io/toml_reader.h"

namespace screwdem {

/// The screw's extent along its axis (m), for the checks of [measure]
/// against it; none where a scene has no screw.
struct ScrewExtent {
  bool present = false;
  double lo = 0, hi = 0;
};

/// Read [measure]: flowrate windows and regime times, study boxes by name
/// and custom boxes, drive torque, blade tips, force network, velocity
/// field; blade tips past either end of the scene's screw are refused.
MeasureSpec read_measure_spec(TomlTable& table, const ScrewExtent& screw);

}  // namespace screwdem
