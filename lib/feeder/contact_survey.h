// A walk over the particle-particle contacts of a state, with their contact
// point and normal force, for measurements (not for the step).
#pragma once

#include <cmath>

#include "dem/contact_law.h"
#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// One particle-particle contact as the measurements see it.
struct PairContact {
  std::size_t i = 0, j = 0;  ///< particle slots
  Vec3 point;                ///< contact point, m: centre of i + a_i n
  Vec3 normal;               ///< unit, from i to j
  double overlap = 0;        ///< m
  double normal_force = 0;   ///< |f_en + f_dn|, N (damping with the current velocities)
};

/// Call `visit(const PairContact&)` for every pair in contact (overlap > 0).
template <class Visit>
void for_each_pair_contact(const Scene& scene, const State& state, Visit&& visit) {
  if (!state.lists_current()) return;
  const Particles& p = state.particles;
  const std::size_t nt = scene.particle_types.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = state.pairs.offset[i]; k < state.pairs.offset[i + 1]; ++k) {
      const std::size_t j = state.pairs.partner[k];
      const Vec3 d = p.position[j] - p.position[i];
      const double dist = d.norm();
      const PairCoefficients& c = scene.particle_pairs[p.type[i] * nt + p.type[j]];
      const double overlap = c.radius_sum - dist;
      if (overlap <= 0) continue;
      PairContact pc;
      pc.i = i;
      pc.j = j;
      pc.normal = d / dist;
      pc.overlap = overlap;
      pc.point = p.position[i] + c.arm_i * dist * pc.normal;
      const double sqrt_rd = std::sqrt(c.r_star * overlap);
      double f = c.hertz * sqrt_rd * overlap;
      if (scene.effects.damping) {
        const double v_n = (p.velocity[i] - p.velocity[j]).dot(pc.normal);
        f += c.damping_n * std::sqrt(c.damping_base * sqrt_rd) * v_n;
      }
      pc.normal_force = std::abs(f);
      visit(pc);
    }
  }
}

}  // namespace screwdem
