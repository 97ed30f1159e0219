// The sinks stage: particles leave through outlets (discharged, recorded)
// or, if something leaks, through the domain boundary (lost, warned).
#pragma once

#include <cstddef>

#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// Whether a particle centred at x leaves the run: outside the domain or
/// inside an outlet region.
inline bool leaves(const Scene& scene, const Vec3& x) {
  bool out = !scene.domain.contains(x);
  for (const Outlet& o : scene.outlets) out = out || o.region.contains(x);
  return out;
}

/// Remove particles whose centre is inside an outlet region (recorded in
/// State::discharges with the time) or outside the domain (counted in
/// ledger.lost, with a warning on stderr for the first few). `leaving` is
/// how many particles leaves() holds for, counted by the drift (the step's
/// first half, each thread over its own particles): 0 returns at once, with
/// no scan. Returns how many were removed.
std::size_t remove_particles(const Scene& scene, State& state, std::size_t leaving);

}  // namespace screwdem
