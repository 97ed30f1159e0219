// What makes a run fail of itself (besides a non-finite state, which the
// step reports): particles lost beyond the scene's limit.
#pragma once

#include <string>

#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// Whether the scene's step is forced above its stable limit ([time_step]
/// force = true with a step over kMaxRayleighFraction of the Rayleigh time).
bool time_step_forced_past_limit(const Scene& scene);

/// Why the run must stop for its losses, "" while it may go on. Lost
/// particles left the domain elsewhere than through an outlet; the run fails
/// when more than [run] max_lost_fraction of the particles inserted are
/// lost, and at the first loss when its time step is forced past the limit
/// (the step is then the likely cause).
std::string losses_beyond_limit(const Scene& scene, const State& state);

}  // namespace screwdem
