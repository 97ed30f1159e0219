// The contact laws of paper-model.md for one contact, particle-particle or
// particle-wall. Forces in N, torques in N m, lengths in m, times in s.
// Sign convention: n is the unit normal from i to its partner j; the kernel
// returns the force on i; "relative" means of i with respect to j.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/vec3.h"

namespace screwdem {

/// Coefficients of one pair of particle types, or of a particle type and a
/// wall, derived once when the scene loads.
struct PairCoefficients {
  double e_star = 0;          ///< effective Young's modulus E*, Pa
  double sliding = 0;         ///< mu_s, -
  double mindlin = 0;         ///< (2 - nu) / (2 (1 - nu)), -
  double rolling = 0;         ///< mu_r, - (torque mu_r R* |f_en|)
  double damping_n = 0;       ///< c_n, -
  double damping_t = 0;       ///< c_t, -
  double cohesion_force = 0;  ///< F_c = k |m g|, N
  double cohesion_range = 0;  ///< largest surface gap with cohesion, m
};

/// Geometry and kinematics of one contact, filled by the caller.
struct ContactGeometry {
  Vec3 n;                  ///< unit normal from i toward j
  double overlap;          ///< delta_n = R_i + R_j - |r_j - r_i| (walls: R_i - distance), m
  double r_star;           ///< R*, m
  double m_star;           ///< m*, kg
  double arm_i;            ///< centre of i to contact point, m
  double arm_j;            ///< centre of j to contact point, m (0 for walls)
  double inv_inertia_sum;  ///< 1/I_i + 1/I_j, 1/(kg m^2) (walls: 1/I_i)
};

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

/// Rotate the tangential history `h` into the plane normal to `n`, keeping
/// its length (the contact frame turns; the stored displacement does not shrink).
inline void rotate_history(Vec3& h, const Vec3& n) {
  const double before = h.squaredNorm();
  if (before == 0.0) return;
  h -= h.dot(n) * n;
  const double after = h.squaredNorm();
  if (after > 0.0) h *= std::sqrt(before / after);
}

/// One contact's forces and torques. `v_i`, `v_j`: centre velocities (for a
/// wall, v_j is the wall's velocity at the contact point and arm_j = 0);
/// `w_i`, `w_j`: angular velocities, rad/s; `history`: accumulated
/// tangential displacement of i relative to j, m, updated in place; `dt`: s.
template <class Fx>
inline void contact_law(const PairCoefficients& c, const ContactGeometry& g, const Vec3& v_i,
                        const Vec3& v_j, const Vec3& w_i, const Vec3& w_j, double dt,
                        [[maybe_unused]] Vec3& history, ContactResult& out) {
  out = ContactResult{};
  if (g.overlap > 0.0) {
    // hertz: |f_en| = 4/3 E* sqrt(R*) delta^(3/2)
    const double sqrt_rd = std::sqrt(g.r_star * g.overlap);
    const double f_en = 4.0 / 3.0 * c.e_star * sqrt_rd * g.overlap;
    out.normal_elastic = f_en;

    // relative velocity of i's contact point with respect to j's
    const Vec3 v_rel = v_i - v_j + (g.arm_i * w_i + g.arm_j * w_j).cross(g.n);
    const double v_n = v_rel.dot(g.n);  // > 0 while approaching

    // normal damping: c_n sqrt(6 m* E* sqrt(R* delta)) v_n, adds to repulsion on approach
    double f_normal = f_en;
    if constexpr (Fx::damping)
      f_normal += c.damping_n * std::sqrt(6.0 * g.m_star * c.e_star * sqrt_rd) * v_n;
    out.force_i = -f_normal * g.n;

    if constexpr (Fx::friction) {
      // mindlin-deresiewicz: history in the tangent plane, grows with v_t dt
      const Vec3 v_t = v_rel - v_n * g.n;
      rotate_history(history, g.n);
      history += v_t * dt;
      const double slip_limit = c.sliding * g.overlap * c.mindlin;  // delta_t,max
      const double slip = history.norm();
      Vec3 f_t = Vec3::Zero();
      if (slip >= slip_limit) {
        // coulomb sliding; the history stays at the limit
        if (slip > 0.0) {
          const Vec3 t_hat = history / slip;
          history = slip_limit * t_hat;
          f_t = -c.sliding * f_en * t_hat;
        }
      } else {
        const double s = 1.0 - slip / slip_limit;  // 1 - delta_t / delta_t,max, in (0, 1]
        if (slip > 0.0) f_t = -c.sliding * f_en * (1.0 - s * std::sqrt(s)) / slip * history;
        // tangential damping: 6 mu_s m* |f_en| sqrt(s) / delta_t,max simplifies to
        // 8 m* E* sqrt(R* delta) sqrt(s) / mindlin, which stays finite as delta -> 0
        if constexpr (Fx::damping)
          f_t -= c.damping_t *
                 std::sqrt(8.0 * g.m_star * c.e_star * sqrt_rd * std::sqrt(s) / c.mindlin) * v_t;
      }
      out.force_i += f_t;
      // torque of the tangential force about each centre
      out.torque_i = g.arm_i * g.n.cross(f_t);
      out.torque_j = g.arm_j * g.n.cross(f_t);
    }

    if constexpr (Fx::rolling) {
      // rolling friction mu_r R* |f_en| against the relative spin, capped so
      // that this torque alone cannot reverse the relative spin in one step
      const Vec3 w_rel = w_i - w_j;
      const double spin = w_rel.norm();
      if (spin > 0.0) {
        const double cap = spin / (dt * g.inv_inertia_sum);
        const double t_r = std::min(c.rolling * g.r_star * f_en, cap);
        const Vec3 torque = (-t_r / spin) * w_rel;
        out.torque_i += torque;
        out.torque_j -= torque;
      }
    }
  } else {
    if constexpr (Fx::friction) history.setZero();  // contact lost: history ends
  }

  if constexpr (Fx::cohesion) {
    // constant attraction k|mg| toward j while the gap is below the range
    if (-g.overlap < c.cohesion_range) out.force_i += c.cohesion_force * g.n;
  }
}

}  // namespace screwdem
