#include "dem/contact_law.h"

namespace screwdem {

PairCoefficients pair_coefficients(const Material& a, const Material& b,
                                   const ContactParameters& p, double radius_i, double mass_i,
                                   double radius_j, double mass_j, bool cohesion, double weight,
                                   double diameter, double dt) {
  const bool wall = radius_j == 0.0;
  PairCoefficients c;
  c.e_star = effective_modulus(a, b);
  c.mindlin = mindlin_factor(a, b);
  c.sliding = p.sliding_friction;
  c.rolling = p.rolling_friction;
  c.damping_n = p.normal_damping;
  c.damping_t = p.tangential_damping;
  if (cohesion) {
    c.cohesion_force = p.cohesion * weight;
    c.cohesion_range = p.cohesion_range * diameter;
  }
  // geometry: a wall is a partner of infinite radius and mass
  c.r_star = wall ? radius_i : radius_i * radius_j / (radius_i + radius_j);
  c.m_star = wall ? mass_i : mass_i * mass_j / (mass_i + mass_j);
  c.radius_sum = radius_i + radius_j;
  c.reach2 = (c.radius_sum + c.cohesion_range) * (c.radius_sum + c.cohesion_range);
  c.arm_i = wall ? 1.0 : radius_i / c.radius_sum;
  c.arm_j = wall ? 0.0 : radius_j / c.radius_sum;
  const double inertia_i = 0.4 * mass_i * radius_i * radius_i;
  const double inv_inertia_sum = 1.0 / inertia_i + (wall ? 0.0 : 1.0 / (0.4 * mass_j * radius_j * radius_j));
  // derived products
  c.hertz = 4.0 / 3.0 * c.e_star;
  c.damping_base = 6.0 * c.m_star * c.e_star;
  c.damping_t_factor = c.damping_t * std::sqrt(8.0 / (6.0 * c.mindlin));
  c.slip_factor = c.sliding * c.mindlin;
  c.rolling_factor = c.rolling * c.r_star;
  c.spin_cap = 1.0 / (dt * inv_inertia_sum);
  return c;
}

}  // namespace screwdem
