#include "dem/diagnostics.h"

#include "dem/contact_law.h"

namespace screwdem {

Energies kinetic_energies(const Scene& scene, const State& state) {
  const Particles& p = state.particles;
  Energies e;
  for (std::size_t i = 0; i < p.size(); ++i) {
    e.translational += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    e.rotational += 0.5 / p.inv_inertia[i] * p.angular_velocity[i].squaredNorm();
    if (scene.effects.gravity) e.gravitational -= p.mass[i] * scene.gravity.dot(p.position[i]);
  }
  return e;
}

ContactCensus contact_census(const Scene& scene, const State& state) {
  ContactCensus c;
  c.energies = kinetic_energies(scene, state);
  const Particles& p = state.particles;
  if (!state.lists_current()) return c;
  const std::size_t nt = scene.particle_types.size(), nb = scene.bodies.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = state.pairs.offset[i]; k < state.pairs.offset[i + 1]; ++k) {
      const std::uint32_t j = state.pairs.partner[k];
      const double overlap = p.radius[i] + p.radius[j] - (p.position[j] - p.position[i]).norm();
      if (overlap <= 0) continue;
      ++c.particle_contacts;
      const PairCoefficients& pc = scene.particle_pairs[p.type[i] * nt + p.type[j]];
      c.energies.elastic += hertz_energy(pc.e_star, pc.r_star, overlap);
    }
    for (std::uint32_t k = state.walls.offset[i]; k < state.walls.offset[i + 1]; ++k) {
      const WallPart& wp = scene.wall_parts[state.walls.part[k]];
      const Body& body = scene.bodies[wp.body];
      WallSample s;
      if (!query_wall(body, state.poses[wp.body], *body.parts[wp.part], p.position[i], p.radius[i], s))
        continue;
      const double overlap = p.radius[i] - s.distance;
      if (overlap <= 0) continue;
      ++c.wall_contacts;
      c.energies.elastic +=
          hertz_energy(scene.wall_pairs[p.type[i] * nb + wp.body].e_star, p.radius[i], overlap);
    }
  }
  return c;
}

}  // namespace screwdem
