// Velocity Verlet (kick-drift-kick) for translation and rotation of spheres.
#pragma once

#include <cstddef>

#include "dem/particles.h"
#include "dem/scene.h"
#include "dem/thread_ranges.h"

namespace screwdem {

/// What the first half of a step reports to the State's bookkeeping.
struct DriftResult {
  double max_displacement2 = 0;  ///< largest squared displacement since the last rebuild, m^2
  bool finite = true;            ///< every position and velocity is still finite
  std::size_t leaving = 0;       ///< particles now outside the domain or in an outlet (Leaves)
};

/// First half of a step: v += dt/2 (F/m + g), w += dt/2 T/I, then
/// x += dt v, with the scene's dt and gravity (none when the scene's effects
/// leave it out). Thread t of `threads` integrates range t of `ranges` (the
/// force stage's, so that a particle's data stays on the core that computed
/// its forces); ranges that do not fit are replaced by even ones. Each thread
/// also counts its particles that leave (Leaves; the sinks then skip their scan
/// when none does: a serial scan of every position made the next drift's
/// writes cross between cores). A non-finite position must stop the step
/// before the sinks, which would count it as lost, and before the cell grid,
/// which cannot bin it.
DriftResult kick_drift(const Scene& scene, Particles& p, const ThreadRanges& ranges, int threads);

/// Second half of a step for particles lo..hi: v += dt/2 (F/m + g),
/// w += dt/2 T/I. The force stage calls it from each thread as soon as its
/// own particles' forces are complete (ForceStageEnd). Returns false if a
/// velocity became non-finite (the caller names the particle).
bool kick(const Scene& scene, Particles& p, std::size_t lo, std::size_t hi);

}  // namespace screwdem
