// Normal viscous damping (Tsuji): c_n sqrt(6 m* E* sqrt(R* delta)) v_n,
// adding to the repulsion on approach. [effects] damping.
#pragma once

#include <cmath>

#include "dem/contact_lane.h"

namespace screwdem {

struct NormalDampingLaw : LawDefaults {
  struct Coefficients {
    double damping_n = 0;     ///< c_n, -
    double damping_base = 0;  ///< 6 m* E*, kg Pa
  };
  static constexpr LawPhase phase = LawPhase::normal;
  template <class Fx>
  static constexpr bool enabled = Fx::damping;

  static void derive(const PairInput& in, const PairGeometry& g, Coefficients& k) {
    k.damping_n = in.parameters.normal_damping;
    k.damping_base = 6.0 * g.m_star * effective_modulus(in.a, in.b);
  }
  /// Reads Hertz's contact_root; writes damping_root, which tangential
  /// damping reuses.
  template <class Pair>
  SCREWDEM_HOT static void apply(const Pair& c, ContactLane& l) {
    l.damping_root = std::sqrt(c.damping_base * l.contact_root);
    l.normal += c.damping_n * l.damping_root * l.v_n;
  }
};

/// Coefficient of restitution of the normal law with damping c_n (-). With
/// this damping form it depends on c_n only, not on speed, size or material
/// (c_n = 0.3 gives 0.39).
double restitution_of_damping(double c_n);
/// The c_n that gives restitution `e` in (0, 1].
double damping_for_restitution(double e);

}  // namespace screwdem
