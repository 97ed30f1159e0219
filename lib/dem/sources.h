// The sources stage: particles created by the scene's fills.
#pragma once

#include <cstddef>

#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// Append one particle of `type` at `position` (m) with `velocity` (m/s);
/// gives it the next id and its derived mass and inertia.
void add_particle(const Scene& scene, State& state, int type, const Vec3& position,
                  const Vec3& velocity);

/// Create the particles the fills owe at state.time: a `random` fill places
/// all its particles at once at random places that overlap neither other
/// particles nor walls (throws if the region cannot hold them); a `pour`
/// fill places rate * interval particles per batch, leaving for later what
/// does not fit yet; a replenishing fill pours again what was discharged.
/// Seeded by State::rng. Returns how many were added.
std::size_t insert_particles(const Scene& scene, State& state);

/// True when every fill has created its first `count` particles.
bool fills_complete(const Scene& scene, const State& state);

/// Throws Error naming the fill, the count placed and why, when a fill has
/// not placed its count by its max_time (a region that stays full: the
/// container is closed or holds fewer than the count).
void stop_overdue_fills(const Scene& scene, const State& state);

}  // namespace screwdem
