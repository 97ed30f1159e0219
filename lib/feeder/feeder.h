// The screw feeder of the study as a parametric scene: a [feeder] table
// becomes the bin, trough, casing and turning screw, the fill and the outlet.
#pragma once

#include <string>

#include "dem/scene.h"
#include "io/toml_reader.h"
#include "io/wall_shapes.h"
#include "screws/design.h"

namespace screwdem {

/// What the [feeder] table resolved to (kept with the scene for the
/// measurements: blade area, the screw body, the outlet).
struct FeederInfo {
  bool present = false;
  ScrewDesign design;           ///< the screw, fitted to the casing
  int screw_body = -1;          ///< index into Scene::bodies
  int outlet = -1;              ///< index into Scene::outlets
  double rpm = 0;               ///< signed, about +x (the sense that conveys toward the outlet)
  double blade_area_per_pitch = 0;  ///< m^2, the study's normalisation
  /// particles/s the screw sweeps at its speed: blade area per pitch x pitch
  /// x turns per second x solid fraction 0.55 / particle volume (the swept-volume
  /// throughput of a screw, a sanity reference next to the study's flowrates)
  double swept_throughput = 0;
  double bin_length = 0, bin_width = 0, bin_height = 0, floor_height = 0;
  double casing_radius = 0, casing_length = 0;
  bool lid = true;  ///< the bin is closed at bin_height
};

/// Add the feeder's walls, fill, outlet and domain to `scene` from the
/// [feeder] table. Particle types, materials and the skin must already be in
/// the scene. Every length has the study's value as its default.
FeederInfo read_feeder(TomlTable& feeder, const WallShapeContext& context, Scene& scene);

}  // namespace screwdem
