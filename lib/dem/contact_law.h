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

/// Zero a history slot, writing memory only when it is not zero already
/// (most list entries are not in contact, most of the time).
SCREWDEM_HOT void clear_history(Vec3& h) {
  if (h.x() != 0.0 || h.y() != 0.0 || h.z() != 0.0) h.setZero();
}

/// One contact in lane form: plain doubles and selects instead of branches,
/// so the force loop runs it over a block of contacts with SIMD. Inputs: the
/// unit normal n from i to j; the overlap delta_n, m (negative: a gap); the
/// relative velocity v of i's contact point with respect to j's, m/s; the
/// relative spin w = w_i - w_j, rad/s; the arms a_i, a_j from the centres to
/// the contact point, m (walls: a_j = 0); the step dt, s. In/out: the
/// tangential displacement h of i relative to j, m. Outputs: the force f on
/// i, N, and the torques t_i, t_j, N m. Every law is exactly that of
/// docs/physics.md; a contact that is not touching gets no force but
/// cohesion, and its history is cleared.
template <class Fx>
SCREWDEM_HOT void contact_lane(const PairCoefficients& c, double nx, double ny, double nz,
                               double overlap, double vx, double vy, double vz, double wx,
                               double wy, double wz, double arm_i, double arm_j, double dt,
                               double& hx, double& hy, double& hz, double& fx, double& fy,
                               double& fz, double& tix, double& tiy, double& tiz, double& tjx,
                               double& tjy, double& tjz) {
  // hertz: |f_en| = 4/3 E* sqrt(R*) delta^(3/2); zero when not touching
  const bool touching = overlap > 0.0;
  const double delta = touching ? overlap : 0.0;
  const double sqrt_rd = std::sqrt(c.r_star * delta);
  const double f_en = c.hertz * sqrt_rd * delta;
  const double v_n = vx * nx + vy * ny + vz * nz;  // > 0 while approaching

  // normal damping: c_n sqrt(6 m* E* sqrt(R* delta)) v_n, adds to repulsion on approach
  double f_normal = f_en;
  [[maybe_unused]] double damping = 0.0;
  if constexpr (Fx::damping) {
    damping = std::sqrt(c.damping_base * sqrt_rd);
    f_normal += c.damping_n * damping * v_n;
  }
  fx = -f_normal * nx;
  fy = -f_normal * ny;
  fz = -f_normal * nz;
  tix = tiy = tiz = tjx = tjy = tjz = 0.0;

  if constexpr (Fx::friction) {
    // the history turns into the tangent plane keeping its length, then grows by v_t dt
    const double vtx = vx - v_n * nx, vty = vy - v_n * ny, vtz = vz - v_n * nz;
    const double before = hx * hx + hy * hy + hz * hz;
    const double hn = hx * nx + hy * ny + hz * nz;
    double px = hx - hn * nx, py = hy - hn * ny, pz = hz - hn * nz;
    const double after = px * px + py * py + pz * pz;
    const double keep = std::sqrt(after > 0.0 ? before / after : 1.0);
    px = px * keep + vtx * dt;
    py = py * keep + vty * dt;
    pz = pz * keep + vtz * dt;

    // mindlin-deresiewicz up to delta_t,max = mu_s delta (2 - nu)/(2 (1 - nu)), then coulomb
    const double limit = c.slip_factor * delta;
    const double slip = std::sqrt(px * px + py * py + pz * pz);
    const bool sliding = slip >= limit;
    const double inv_slip = slip > 0.0 ? 1.0 / slip : 0.0;
    const double s = sliding ? 0.0 : 1.0 - slip / std::max(limit, 1e-300);  // 1 - delta_t/delta_t,max
    const double sqrt_s = std::sqrt(s);
    const double shape = sliding ? 1.0 : 1.0 - s * sqrt_s;  // 1 - (1 - x)^(3/2), 1 when sliding
    const double elastic = -c.sliding * f_en * shape * inv_slip;
    double ftx = elastic * px, fty = elastic * py, ftz = elastic * pz;
    if constexpr (Fx::damping) {
      // tangential damping while sticking: 6 mu_s m* |f_en| sqrt(s) / delta_t,max is
      // 8 m* E* sqrt(R* delta) sqrt(s) / mindlin, finite as delta -> 0
      const double d_t = sliding ? 0.0 : c.damping_t_factor * damping * std::sqrt(sqrt_s);
      ftx -= d_t * vtx;
      fty -= d_t * vty;
      ftz -= d_t * vtz;
    }
    // sliding holds the history at the limit; a lost contact clears it
    const double h_scale = touching ? (sliding ? limit * inv_slip : 1.0) : 0.0;
    hx = px * h_scale;
    hy = py * h_scale;
    hz = pz * h_scale;
    fx += ftx;
    fy += fty;
    fz += ftz;
    // torque of the tangential force about each centre: a n x f_t
    const double cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
    tix = arm_i * cx;
    tiy = arm_i * cy;
    tiz = arm_i * cz;
    tjx = arm_j * cx;
    tjy = arm_j * cy;
    tjz = arm_j * cz;
  }

  if constexpr (Fx::rolling) {
    // rolling friction mu_r R* |f_en| against the relative spin, capped so
    // that this torque alone cannot reverse the relative spin in one step
    const double spin = std::sqrt(wx * wx + wy * wy + wz * wz);
    const double inv_spin = spin > 0.0 ? 1.0 / spin : 0.0;
    const double t_r = std::min(c.rolling_factor * f_en, c.spin_cap * spin) * inv_spin;
    tix -= t_r * wx;
    tiy -= t_r * wy;
    tiz -= t_r * wz;
    tjx += t_r * wx;
    tjy += t_r * wy;
    tjz += t_r * wz;
  }

  if constexpr (Fx::cohesion) {
    // constant attraction k|mg| toward j while the gap is below the range
    const double f_c = -overlap < c.cohesion_range ? c.cohesion_force : 0.0;
    fx += f_c * nx;
    fy += f_c * ny;
    fz += f_c * nz;
  }
}

/// The same law for one contact with vectors (tests, tools): `v_i`, `v_j`
/// centre velocities (walls: the wall's velocity at the contact point),
/// `w_i`, `w_j` angular velocities; the relative velocity of the contact
/// points is formed here.
template <class Fx>
inline void contact_law(const PairCoefficients& c, const Vec3& n, double overlap, double arm_i,
                        double arm_j, const Vec3& v_i, const Vec3& v_j, const Vec3& w_i,
                        const Vec3& w_j, double dt, Vec3& history, ContactResult& out) {
  const Vec3 v = v_i - v_j + (arm_i * w_i + arm_j * w_j).cross(n);
  const Vec3 w = w_i - w_j;
  contact_lane<Fx>(c, n.x(), n.y(), n.z(), overlap, v.x(), v.y(), v.z(), w.x(), w.y(), w.z(),
                   arm_i, arm_j, dt, history.x(), history.y(), history.z(), out.force_i.x(),
                   out.force_i.y(), out.force_i.z(), out.torque_i.x(), out.torque_i.y(),
                   out.torque_i.z(), out.torque_j.x(), out.torque_j.y(), out.torque_j.z());
  out.normal_elastic = overlap > 0 ? c.hertz * std::sqrt(c.r_star * overlap) * overlap : 0.0;
}

}  // namespace screwdem
