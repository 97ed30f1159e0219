// Tangential viscous damping while sticking: 6 mu_s m* |f_en| sqrt(s) /
// delta_t,max with s = 1 - delta_t / delta_t,max, which is 8 m* E*
// sqrt(R* delta) sqrt(s) / mindlin, finite as delta -> 0; none while
// sliding. [effects] damping, with tangential_friction.
#pragma once

#include <cmath>

#include "dem/contact_lane.h"
#include "dem/material.h"

namespace screwdem {

struct TangentialDampingLaw : LawDefaults {
  struct Coefficients {
    double damping_t = 0;  ///< c_t, -
    double damping_t_factor =
        0;  ///< c_t sqrt(8 / (6 mindlin)): tangential over normal damping base
  };
  static constexpr LawPhase phase = LawPhase::tangential;
  template <class Fx>
  static constexpr bool enabled = Fx::damping&& Fx::friction;

  static void derive(const PairInput& in, const PairGeometry&, Coefficients& k) {
    k.damping_t = in.parameters.tangential_damping;
    k.damping_t_factor = k.damping_t * std::sqrt(8.0 / (6.0 * mindlin_factor(in.a, in.b)));
  }
  /// Reads normal damping's damping_root and Mindlin's stick state.
  template <class Pair>
  SCREWDEM_HOT static void apply(const Pair& c, ContactLane& l) {
    const double d_t =
        l.sliding ? 0.0 : c.damping_t_factor * l.damping_root * std::sqrt(l.stick_root);
    l.ftx -= d_t * l.vtx;
    l.fty -= d_t * l.vty;
    l.ftz -= d_t * l.vtz;
  }
};

}  // namespace screwdem
