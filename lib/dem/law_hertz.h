// Normal elastic force, Hertz: |f_en| = 4/3 E* sqrt(R*) delta^(3/2),
// repulsive, zero when not touching. Always on.
#pragma once

#include <cmath>

#include "dem/contact_lane.h"

namespace screwdem {

struct HertzLaw : LawDefaults {
  struct Coefficients {
    double e_star = 0;  ///< effective Young's modulus E*, Pa
    double hertz = 0;   ///< 4/3 E*, Pa
  };
  static constexpr LawPhase phase = LawPhase::elastic;
  template <class Fx>
  static constexpr bool enabled = true;

  static void derive(const PairInput& in, const PairGeometry&, Coefficients& k) {
    k.e_star = effective_modulus(in.a, in.b);
    k.hertz = 4.0 / 3.0 * k.e_star;
  }
  template <class Pair>
  SCREWDEM_HOT static void apply(const Pair& c, ContactLane& l) {
    l.contact_root = std::sqrt(c.r_star * l.delta);
    l.elastic = c.hertz * l.contact_root * l.delta;
    l.normal += l.elastic;
  }
};

/// Elastic energy stored in a Hertz contact, J: 8/15 E* sqrt(R*) delta^(5/2).
inline double hertz_energy(double e_star, double r_star, double overlap) {
  return overlap > 0 ? 8.0 / 15.0 * e_star * std::sqrt(r_star * overlap) * overlap * overlap : 0.0;
}

}  // namespace screwdem
