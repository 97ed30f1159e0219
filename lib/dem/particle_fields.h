// The one table of per-particle fields. Allocation, reordering, removal,
// HDF5 snapshots and restart files are all derived from it, so adding a
// field touches one line (the idea of MuJoCo's mjxmacro.h).
#pragma once

#include <cstdint>

#include "core/vec3.h"

// X(type, name, unit, written by, in snapshots)
#define SCREWDEM_PARTICLE_FIELDS(X)                                                \
  X(std::uint64_t, id, "-", "insertion: unique, never reused", true)               \
  X(std::uint32_t, type, "-", "insertion: index into Scene::particle_types", true) \
  X(double, radius, "m", "insertion", true)                                        \
  X(double, mass, "kg", "insertion", false)                                        \
  X(double, inv_mass, "1/kg", "insertion", false)                                  \
  X(double, inv_inertia, "1/(kg m^2)", "insertion: 1/(2/5 m R^2)", false)          \
  X(screwdem::Vec3, position, "m", "integrate", true)                              \
  X(screwdem::Vec3, velocity, "m/s", "integrate", true)                            \
  X(screwdem::Vec3, angular_velocity, "rad/s", "integrate", true)                  \
  X(screwdem::Vec3, force, "N", "forces (contacts only; gravity is in integrate)", \
    true)                                                                          \
  X(screwdem::Vec3, torque, "N m", "forces", false)                                \
  X(screwdem::Vec3, position_at_rebuild, "m", "neighbours", false)
