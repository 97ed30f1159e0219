// The sinks stage: particles leave through outlets (discharged, recorded)
// or, if something leaks, through the domain boundary (lost, warned).
#pragma once

#include <cstddef>

#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// Remove particles whose centre is inside an outlet region (recorded in
/// State::discharges with the time) or outside the domain (counted in
/// ledger.lost, with a warning on stderr for the first few). Returns how
/// many were removed.
std::size_t remove_particles(const Scene& scene, State& state);

}  // namespace screwdem
