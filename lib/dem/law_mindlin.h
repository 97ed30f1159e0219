// Tangential force, Mindlin-Deresiewicz with a Coulomb limit: the history
// of tangential displacement turns into the tangent plane and grows by
// v_t dt; the force follows mu_s |f_en| (1 - (1 - x)^(3/2)) up to
// x = delta_t / delta_t,max = 1, then slides at mu_s |f_en|.
// [effects] tangential_friction.
#pragma once

#include <algorithm>
#include <cmath>

#include "dem/contact_lane.h"

namespace screwdem {

struct MindlinLaw : LawDefaults {
  struct Coefficients {
    double sliding = 0;      ///< mu_s, -
    double mindlin = 0;      ///< (2 - nu) / (2 (1 - nu)), -
    double slip_factor = 0;  ///< mu_s mindlin: delta_t,max / delta_n
  };
  static constexpr LawPhase phase = LawPhase::tangential;
  template <class Fx>
  static constexpr bool enabled = Fx::friction;
  static constexpr bool keeps_history = true;

  static void derive(const PairInput& in, const PairGeometry&, Coefficients& k) {
    k.mindlin = mindlin_factor(in.a, in.b);
    k.sliding = in.parameters.sliding_friction;
    k.slip_factor = k.sliding * k.mindlin;
  }
  /// Reads Hertz's elastic force; writes the tangential velocity and the
  /// stick state (for tangential damping), and the displacement that
  /// store_history keeps.
  template <class Pair>
  SCREWDEM_HOT static void apply(const Pair& c, ContactLane& l) {
    // the history turns into the tangent plane keeping its length, then grows by v_t dt
    l.vtx = l.vx - l.v_n * l.nx;
    l.vty = l.vy - l.v_n * l.ny;
    l.vtz = l.vz - l.v_n * l.nz;
    const double before = l.hx * l.hx + l.hy * l.hy + l.hz * l.hz;
    const double hn = l.hx * l.nx + l.hy * l.ny + l.hz * l.nz;
    double px = l.hx - hn * l.nx, py = l.hy - hn * l.ny, pz = l.hz - hn * l.nz;
    const double after = px * px + py * py + pz * pz;
    const double keep = std::sqrt(after > 0.0 ? before / after : 1.0);
    px = px * keep + l.vtx * l.dt;
    py = py * keep + l.vty * l.dt;
    pz = pz * keep + l.vtz * l.dt;

    // up to delta_t,max = mu_s delta (2 - nu)/(2 (1 - nu)), then coulomb
    const double limit = c.slip_factor * l.delta;
    const double slip = std::sqrt(px * px + py * py + pz * pz);
    l.sliding = slip >= limit;
    const double inv_slip = slip > 0.0 ? 1.0 / slip : 0.0;
    const double s =
        l.sliding ? 0.0 : 1.0 - slip / std::max(limit, 1e-300);  // 1 - delta_t/delta_t,max
    l.stick_root = std::sqrt(s);
    const double shape =
        l.sliding ? 1.0 : 1.0 - s * l.stick_root;  // 1 - (1 - x)^(3/2), 1 when sliding
    const double elastic = -c.sliding * l.elastic * shape * inv_slip;
    l.ftx += elastic * px;
    l.fty += elastic * py;
    l.ftz += elastic * pz;
    l.displacement_x = px;
    l.displacement_y = py;
    l.displacement_z = pz;
    l.slip_limit = limit;
    l.inverse_slip = inv_slip;
  }
  /// Once every tangential law has added its force: the history, held at
  /// the limit while sliding, cleared when the contact is lost.
  template <class Pair>
  SCREWDEM_HOT static void store_history(const Pair&, ContactLane& l) {
    const double h_scale = l.touching ? (l.sliding ? l.slip_limit * l.inverse_slip : 1.0) : 0.0;
    l.hx = l.displacement_x * h_scale;
    l.hy = l.displacement_y * h_scale;
    l.hz = l.displacement_z * h_scale;
  }
};

}  // namespace screwdem
