// Time-step estimates from Rayleigh-wave and Hertz-contact theory.
#pragma once

#include "dem/material.h"

namespace screwdem {

/// Rayleigh time of a sphere, s: pi R sqrt(rho / G) / (0.1631 nu + 0.8766),
/// G = E / (2 (1 + nu)). About 5.5e-5 s for the study's 4 mm particles.
double rayleigh_time(const Material& m, double radius);

/// Duration of a Hertz collision without damping, s:
/// 2.9432 delta_max / v with delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
double hertz_contact_time(double e_star, double r_star, double m_star, double impact_speed);

/// Largest overlap of that collision, m.
double hertz_max_overlap(double e_star, double r_star, double m_star, double impact_speed);

/// A step larger than this fraction of the Rayleigh time is refused unless
/// the scene sets time_step.force (see docs/physics.md: above it a Hertz
/// contact is resolved by too few steps and energy grows).
inline constexpr double kMaxRayleighFraction = 0.5;

}  // namespace screwdem
