// Rolling friction: a torque mu_r R* |f_en| against the relative spin,
// capped so that it alone cannot reverse the relative spin in one step.
// [effects] rolling_friction.
#pragma once

#include <algorithm>
#include <cmath>

#include "dem/contact_lane.h"

namespace screwdem {

struct RollingFrictionLaw : LawDefaults {
  struct Coefficients {
    double rolling = 0;         ///< mu_r, -
    double rolling_factor = 0;  ///< mu_r R*, m
    double spin_cap = 0;        ///< 1 / (dt (1/I_i + 1/I_j)), N m s: largest torque / |w_rel|
  };
  static constexpr LawPhase phase = LawPhase::torque;
  template <class Fx>
  static constexpr bool enabled = Fx::rolling;

  static void derive(const PairInput& in, const PairGeometry& g, Coefficients& k) {
    // a hair under the torque that stops the spin in exactly one step: at
    // that torque the two half kicks of velocity Verlet land on zero, and
    // rounding could land just past it, reversing the spin by a few ulp
    constexpr double kSpinCapMargin = 1.0 - 1e-6;
    const double inertia_i = 0.4 * in.mass_i * in.radius_i * in.radius_i;
    const double inv_inertia_sum =
        1.0 / inertia_i + (in.wall() ? 0.0 : 1.0 / (0.4 * in.mass_j * in.radius_j * in.radius_j));
    k.rolling = in.parameters.rolling_friction;
    k.rolling_factor = k.rolling * g.r_star;
    k.spin_cap = kSpinCapMargin / (in.dt * inv_inertia_sum);
  }
  /// Reads Hertz's elastic force.
  template <class Pair>
  SCREWDEM_HOT static void apply(const Pair& c, ContactLane& l) {
    const double spin = std::sqrt(l.wx * l.wx + l.wy * l.wy + l.wz * l.wz);
    const double inv_spin = spin > 0.0 ? 1.0 / spin : 0.0;
    const double t_r = std::min(c.rolling_factor * l.elastic, c.spin_cap * spin) * inv_spin;
    // the multiply-adds spelt out (see law_constant_cohesion.h)
    l.tix = std::fma(-t_r, l.wx, l.tix);
    l.tiy = std::fma(-t_r, l.wy, l.tiy);
    l.tiz = std::fma(-t_r, l.wz, l.tiz);
    l.tjx = std::fma(t_r, l.wx, l.tjx);
    l.tjy = std::fma(t_r, l.wy, l.tjy);
    l.tjz = std::fma(t_r, l.wz, l.tjz);
  }
};

}  // namespace screwdem
