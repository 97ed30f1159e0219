// Scalar diagnostics of a state: energies and contact counts.
#pragma once

#include <cstddef>

#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// Energies of the particles, J.
struct Energies {
  double translational = 0;  ///< sum 1/2 m v^2
  double rotational = 0;     ///< sum 1/2 I w^2
  double gravitational = 0;  ///< sum -m g . x (zero at the origin)
  double elastic = 0;        ///< Hertz energy stored in all contacts
  double kinetic() const { return translational + rotational; }
  double total() const { return translational + rotational + gravitational + elastic; }
};

/// Kinetic and gravitational energy, J (cheap: one pass over particles).
Energies kinetic_energies(const Scene& scene, const State& state);

/// Everything in Energies plus contact counts (one pass over all lists).
struct ContactCensus {
  Energies energies;
  std::size_t particle_contacts = 0;  ///< pairs with overlap > 0
  std::size_t wall_contacts = 0;      ///< particle-wall part contacts with overlap > 0
};
ContactCensus contact_census(const Scene& scene, const State& state);

}  // namespace screwdem
