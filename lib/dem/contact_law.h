// The contact laws of paper-model.md for one contact, particle-particle or
// particle-wall. Forces in N, torques in N m, lengths in m, times in s.
// Sign convention: n is the unit normal from i to its partner j; the kernel
// returns the force on i; "relative" means of i with respect to j.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vec3.h"
#include "dem/material.h"

namespace screwdem {

/// Everything the laws need about one pair of particle types, or a particle
/// type and a wall, derived once when the scene loads. Particle types are
/// mono-sized, so effective radius and mass are per pair of types too.
struct PairCoefficients {
  // the user's coefficients
  double e_star = 0;          ///< effective Young's modulus E*, Pa
  double sliding = 0;         ///< mu_s, -
  double mindlin = 0;         ///< (2 - nu) / (2 (1 - nu)), -
  double rolling = 0;         ///< mu_r, - (torque mu_r R* |f_en|)
  double damping_n = 0;       ///< c_n, -
  double damping_t = 0;       ///< c_t, -
  double cohesion_force = 0;  ///< F_c = k |m g|, N
  double cohesion_range = 0;  ///< largest surface gap with cohesion, m
  // the pair's geometry
  double r_star = 0;           ///< R*, m (walls: R_i)
  double m_star = 0;           ///< m*, kg (walls: m_i)
  double radius_sum = 0;       ///< R_i + R_j, m (walls: R_i)
  double reach2 = 0;           ///< (R_i + R_j + cohesion range)^2, m^2: beyond it nothing acts
  double arm_i = 0, arm_j = 0; ///< R_i / (R_i + R_j), R_j / (R_i + R_j) (walls: 1, 0)
  // products of the above that the kernel would otherwise recompute per contact
  double hertz = 0;           ///< 4/3 E*, Pa
  double damping_base = 0;    ///< 6 m* E*, kg Pa
  double damping_t_factor = 0;  ///< c_t sqrt(8 / (6 mindlin)): tangential over normal damping base
  double slip_factor = 0;     ///< mu_s mindlin: delta_t,max / delta_n
  double rolling_factor = 0;  ///< mu_r R*, m
  double spin_cap = 0;        ///< 1 / (dt (1/I_i + 1/I_j)), N m s: largest torque / |w_rel|
};

/// The coefficients of one pair. `radius_j` = 0 and `mass_j` = 0 mean a wall
/// (infinite radius and mass). `weight` (N) is the |mg| that k multiplies,
/// `diameter` (m) the d_p that cohesion_range multiplies, `dt` the step (s).
PairCoefficients pair_coefficients(const Material& a, const Material& b,
                                   const ContactParameters& p, double radius_i, double mass_i,
                                   double radius_j, double mass_j, bool cohesion, double weight,
                                   double diameter, double dt);

/// Coefficient of restitution of the normal law with damping c_n (-). With
/// this damping form it depends on c_n only, not on speed, size or material
/// (c_n = 0.3 gives 0.39).
double restitution_of_damping(double c_n);
/// The c_n that gives restitution `e` in (0, 1].
double damping_for_restitution(double e);

/// What one contact does to its two partners.
struct ContactResult {
  Vec3 force_i = Vec3::Zero();   ///< force on i, N (on j it is -force_i)
  Vec3 torque_i = Vec3::Zero();  ///< torque on i, N m
  Vec3 torque_j = Vec3::Zero();  ///< torque on j, N m
  double normal_elastic = 0;     ///< |f_en|, N (for measurements)
};

/// Elastic energy stored in a Hertz contact, J: 8/15 E* sqrt(R*) delta^(5/2).
inline double hertz_energy(double e_star, double r_star, double overlap) {
  return overlap > 0 ? 8.0 / 15.0 * e_star * std::sqrt(r_star * overlap) * overlap * overlap : 0.0;
}

/// Inlined into the force loops: these run once per contact per step.
#define SCREWDEM_HOT [[gnu::always_inline]] inline

/// Rotate the tangential history `h` into the plane normal to `n`, keeping
/// its length (the contact frame turns; the stored displacement does not shrink).
SCREWDEM_HOT void rotate_history(Vec3& h, const Vec3& n) {
  const double before = h.squaredNorm();
  if (before == 0.0) return;
  h -= h.dot(n) * n;
  const double after = h.squaredNorm();
  if (after > 0.0) h *= std::sqrt(before / after);
}

/// Zero a history slot, writing memory only when it is not zero already
/// (most list entries are not in contact, most of the time).
SCREWDEM_HOT void clear_history(Vec3& h) {
  if (h.x() != 0.0 || h.y() != 0.0 || h.z() != 0.0) h.setZero();
}

/// One contact's forces and torques, for the effects in `Fx` (an EffectSet).
/// `n`: unit normal from i to j; `overlap`: delta_n, m (negative: a gap);
/// `arm_i`, `arm_j`: centre to contact point, m (walls: arm_j = 0); `v_i`,
/// `v_j`: centre velocities, m/s (walls: the wall's velocity at the contact
/// point); `w_i`, `w_j`: angular velocities, rad/s; `dt`: s; `history`: the
/// tangential displacement of i relative to j, m, updated in place.
template <class Fx>
SCREWDEM_HOT void contact_law(const PairCoefficients& c, const Vec3& n, double overlap,
                              double arm_i, double arm_j, const Vec3& v_i, const Vec3& v_j,
                              const Vec3& w_i, const Vec3& w_j, double dt,
                              [[maybe_unused]] Vec3& history, ContactResult& out) {
  out = ContactResult{};
  if (overlap > 0.0) {
    // hertz: |f_en| = 4/3 E* sqrt(R*) delta^(3/2)
    const double sqrt_rd = std::sqrt(c.r_star * overlap);
    const double f_en = c.hertz * sqrt_rd * overlap;
    out.normal_elastic = f_en;

    // relative velocity of i's contact point with respect to j's
    const Vec3 v_rel = v_i - v_j + (arm_i * w_i + arm_j * w_j).cross(n);
    const double v_n = v_rel.dot(n);  // > 0 while approaching

    // normal damping: c_n sqrt(6 m* E* sqrt(R* delta)) v_n, adds to repulsion on approach
    double f_normal = f_en;
    [[maybe_unused]] double damping = 0;
    if constexpr (Fx::damping) {
      damping = std::sqrt(c.damping_base * sqrt_rd);
      f_normal += c.damping_n * damping * v_n;
    }
    out.force_i = -f_normal * n;

    if constexpr (Fx::friction) {
      // mindlin-deresiewicz: history in the tangent plane, grows with v_t dt
      const Vec3 v_t = v_rel - v_n * n;
      rotate_history(history, n);
      history += v_t * dt;
      const double slip_limit = c.slip_factor * overlap;  // delta_t,max
      const double slip2 = history.squaredNorm();
      Vec3 f_t = Vec3::Zero();
      if (slip2 >= slip_limit * slip_limit) {
        // coulomb sliding: -mu_s |f_en| t_hat; the history stays at the limit
        if (slip2 > 0.0) {
          const double inv_slip = 1.0 / std::sqrt(slip2);
          f_t = (-c.sliding * f_en * inv_slip) * history;
          history *= slip_limit * inv_slip;
        }
      } else {
        const double slip = std::sqrt(slip2);
        const double s = 1.0 - slip / slip_limit;  // 1 - delta_t / delta_t,max, in (0, 1]
        const double sqrt_s = std::sqrt(s);
        if (slip > 0.0) f_t = (-c.sliding * f_en * (1.0 - s * sqrt_s) / slip) * history;
        // tangential damping: 6 mu_s m* |f_en| sqrt(s) / delta_t,max equals
        // 8 m* E* sqrt(R* delta) sqrt(s) / mindlin, finite as delta -> 0
        if constexpr (Fx::damping) f_t -= (c.damping_t_factor * damping * std::sqrt(sqrt_s)) * v_t;
      }
      out.force_i += f_t;
      // torque of the tangential force about each centre
      const Vec3 arm_cross = n.cross(f_t);
      out.torque_i = arm_i * arm_cross;
      out.torque_j = arm_j * arm_cross;
    }

    if constexpr (Fx::rolling) {
      // rolling friction mu_r R* |f_en| against the relative spin, capped so
      // that this torque alone cannot reverse the relative spin in one step
      const Vec3 w_rel = w_i - w_j;
      const double spin2 = w_rel.squaredNorm();
      if (spin2 > 0.0) {
        const double spin = std::sqrt(spin2);
        const double t_r = std::min(c.rolling_factor * f_en, c.spin_cap * spin);
        const Vec3 torque = (-t_r / spin) * w_rel;
        out.torque_i += torque;
        out.torque_j -= torque;
      }
    }
  } else {
    if constexpr (Fx::friction) clear_history(history);  // contact lost: history ends
  }

  if constexpr (Fx::cohesion) {
    // constant attraction k|mg| toward j while the gap is below the range
    if (-overlap < c.cohesion_range) out.force_i += c.cohesion_force * n;
  }
}

}  // namespace screwdem
