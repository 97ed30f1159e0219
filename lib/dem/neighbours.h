// The neighbours stage: cell lists plus Verlet lists with a skin, rebuilt
// when some particle has moved more than half the skin.
#pragma once

#include "dem/cell_grid.h"
#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// Lift tangential histories out of the lists into State::carry, keyed by
/// particle ids, before particles are removed, inserted or reordered.
void detach_contacts(const Scene& scene, State& state);

/// Rebuild if needed: sort particles by cell, list every pair whose surfaces
/// are closer than skin + cohesion range and every wall part within the
/// same reach, and put carried histories back. O(N). Returns true if rebuilt.
bool update_neighbours(const Scene& scene, State& state, CellGrid& grid, int threads);

/// The same lists by brute force, O(N^2); for tests.
PairList brute_force_pairs(const Scene& scene, const State& state);

/// Largest centre distance beyond contact that a pair list keeps, m.
inline double list_margin(const Scene& scene) { return scene.skin + scene.max_cohesion_range; }

}  // namespace screwdem
