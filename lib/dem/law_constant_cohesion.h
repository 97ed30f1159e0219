// Constant-force cohesion: an attraction k |m g| toward j while the surface
// gap is below the range (touching or not). [effects] cohesion, with
// [contact] cohesion (k) and cohesion_range (a fraction of d_p).
#pragma once

#include <cmath>

#include "dem/contact_lane.h"

namespace screwdem {

struct ConstantCohesionLaw : LawDefaults {
  struct Coefficients {
    double cohesion_force = 0;  ///< F_c = k |m g|, N
    double cohesion_range = 0;  ///< largest surface gap with cohesion, m
  };
  static constexpr LawPhase phase = LawPhase::attraction;
  template <class Fx>
  static constexpr bool enabled = Fx::cohesion;
  static constexpr bool acts_across_gap = true;

  static void derive(const PairInput& in, const PairGeometry&, Coefficients& k) {
    if (!in.cohesion) return;
    k.cohesion_force = in.parameters.cohesion * in.weight;
    k.cohesion_range = in.parameters.cohesion_range * in.diameter;
  }
  /// The gap up to which it acts, m.
  static double gap(const Coefficients& k) { return k.cohesion_range; }
  template <class Pair>
  SCREWDEM_HOT static void apply(const Pair& c, ContactLane& l) {
    const double f_c = -l.overlap < c.cohesion_range ? c.cohesion_force : 0.0;
    // the multiply-adds spelt out: which of two products the compiler fuses
    // into a sum depends on the code around it (the loop's remainder
    // fused the other one once the block's coefficients were one row),
    // and a run's bits with it
    l.fx = std::fma(f_c, l.nx, l.fx);
    l.fy = std::fma(f_c, l.ny, l.fy);
    l.fz = std::fma(f_c, l.nz, l.fz);
  }
};

}  // namespace screwdem
