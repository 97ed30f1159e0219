// What a scene asks to measure ([measure] table). Everything is optional and
// costs nothing when absent: measurements run between steps, at the series
// interval, only for what is listed here.
#pragma once

#include <string>
#include <vector>

#include "core/aabb.h"

namespace screwdem {

/// A named axis-aligned box for contact-force sums, m.
struct MeasureBox {
  std::string name;
  Aabb box;
};

/// Contacts in a slab, exported for ParaView as lines between centres.
struct ForceNetworkSpec {
  bool enabled = false;
  int axis = 1;           ///< 0 x, 1 y, 2 z: the slab is normal to this axis
  double lo = -0.002;     ///< m, slab bounds along the axis
  double hi = 0.002;
  double interval = 0.1;  ///< s between exports
};

/// Mean particle velocity binned on a grid, accumulated over the run phase.
struct VelocityFieldSpec {
  bool enabled = false;
  double cell = 0.005;  ///< m, edge of a bin
};

struct MeasureSpec {
  double flowrate_window = 0.1;  ///< s, windows of the flowrate series
  double steady_after = 0.5;     ///< s after the screw starts: the steady period begins (study: ~10 s)
  double arch_time = 0.5;        ///< s at the end of the run judged for a stable arch
  double arch_fraction = 0.02;   ///< stopped below this fraction of the screw's swept throughput
  std::vector<MeasureBox> boxes;      ///< total normal contact force in each, in |mg|
  bool drive_torque = false;          ///< torque about the screw axis (N m) and power (W)
  std::vector<double> blade_tips;     ///< axial positions (m): tip height above/below the axis
  ForceNetworkSpec force_network;
  VelocityFieldSpec velocity_field;
};

/// The study's boxes by name (Li, Hou, Dong, Zou and Yu 2019: A-F and 1-4), in metres in the
/// study's frame (bin x in [-0.150, 0], y in [-0.075, 0.075], axis at z = 0).
/// Throws Error for an unknown name, listing the known ones.
MeasureBox study_box(const std::string& name);
const std::vector<std::string>& study_box_names();

}  // namespace screwdem
