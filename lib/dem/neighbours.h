// The neighbours stage: cell lists plus Verlet lists with a skin, rebuilt
// when some particle has moved more than half the skin.
#pragma once

#include "dem/cell_grid.h"
#include "dem/scene.h"
#include "dem/state.h"
#include "dem/thread_ranges.h"

namespace screwdem {

/// Lift tangential histories out of the lists into State::carry, keyed by
/// particle ids (a state whose lists may be dropped: tests, the API). Steps
/// do not need it: removals and insertions are tracked instead (below).
void detach_contacts(const Scene& scene, State& state);

/// Keep the lists' histories while particles come and go between rebuilds:
/// call before Particles::remove_flagged(removed), and after appending a
/// particle. They update State::list_slot (no-ops on detached lists); the
/// caller asks for the rebuild (State::rebuild_needed).
void track_removed_particles(State& state, const std::vector<char>& removed);
void track_appended_particle(State& state);

/// Rebuild if needed: sort particles by cell, list every pair whose surfaces
/// are closer than skin + cohesion range and every wall part within the
/// same reach, and bring the histories across: from the old lists through
/// State::list_slot and the sort's permutation (a linear scan of each old
/// list), or from the id-keyed carry of a detached state. O(N). Returns true
/// if rebuilt. `owners`: the force stage's ranges of the last steps, if they
/// fit `threads` and the particles (else even ranges are used): each thread
/// sorts and lists mostly the particles it steps next. The lists do not
/// depend on them, nor on the threads.
bool update_neighbours(const Scene& scene, State& state, CellGrid& grid, int threads,
                       const ThreadRanges& owners = {});

/// Lists on `grid`, once, the wall parts each of its cells can come within
/// the largest list reach of (R_max + list margin), so that a rebuild tests
/// a particle against its cell's parts only instead of every part. The
/// lists a rebuild makes are the same with or without (Simulation tags its
/// grid; a grid too large to tag is searched without).
void tag_wall_parts(const Scene& scene, CellGrid& grid);

/// The same lists by brute force, O(N^2); for tests.
PairList brute_force_pairs(const Scene& scene, const State& state);

/// Largest centre distance beyond contact that a pair list keeps, m.
inline double list_margin(const Scene& scene) { return scene.skin + scene.max_cohesion_range; }

}  // namespace screwdem
