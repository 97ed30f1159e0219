// Velocity Verlet (kick-drift-kick) for translation and rotation of spheres.
#pragma once

#include "core/vec3.h"
#include "dem/particles.h"
#include "dem/thread_ranges.h"

namespace screwdem {

/// First half of a step: v += dt/2 (F/m + g), w += dt/2 T/I, then
/// x += dt v. `gravity` in m/s^2 (a scene without gravity uses the
/// instantiation without it). Updates State-level bookkeeping through the
/// return value: the largest squared displacement since the last neighbour
/// rebuild, m^2, and whether every position and velocity is still finite (a
/// non-finite position must stop the step before the sinks, which would
/// count it as lost, and before the cell grid, which cannot bin it).
struct DriftResult {
  double max_displacement2 = 0;
  bool finite = true;
};
/// Thread t of `threads` integrates range t of `ranges` (the force stage's,
/// ThreadRanges); ranges that do not fit are replaced by even ones.
DriftResult kick_drift(Particles& p, double dt, const Vec3& gravity, bool with_gravity,
                       const ThreadRanges& ranges, int threads);

/// Second half of a step: v += dt/2 (F/m + g), w += dt/2 T/I. Returns false
/// if any velocity became non-finite (the caller names the particle).
bool kick(Particles& p, double dt, const Vec3& gravity, bool with_gravity,
          const ThreadRanges& ranges, int threads);

}  // namespace screwdem
