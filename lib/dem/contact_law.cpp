#include "dem/contact_law.h"

namespace screwdem {
namespace {
// fraction of the spin-stopping torque the rolling cap allows (see spin_cap)
constexpr double kSpinCapMargin = 1.0 - 1e-6;
}  // namespace

PairCoefficients pair_coefficients(const Material& a, const Material& b,
                                   const ContactParameters& p, double radius_i, double mass_i,
                                   double radius_j, double mass_j, bool cohesion, double weight,
                                   double diameter, double dt) {
  const bool wall = radius_j == 0.0;
  PairCoefficients c;
  c.e_star = effective_modulus(a, b);
  c.mindlin = mindlin_factor(a, b);
  c.sliding = p.sliding_friction;
  c.rolling = p.rolling_friction;
  c.damping_n = p.normal_damping;
  c.damping_t = p.tangential_damping;
  if (cohesion) {
    c.cohesion_force = p.cohesion * weight;
    c.cohesion_range = p.cohesion_range * diameter;
  }
  // geometry: a wall is a partner of infinite radius and mass
  c.r_star = wall ? radius_i : radius_i * radius_j / (radius_i + radius_j);
  c.m_star = wall ? mass_i : mass_i * mass_j / (mass_i + mass_j);
  c.radius_sum = radius_i + radius_j;
  c.reach2 = (c.radius_sum + c.cohesion_range) * (c.radius_sum + c.cohesion_range);
  c.arm_i = wall ? 1.0 : radius_i / c.radius_sum;
  c.arm_j = wall ? 0.0 : radius_j / c.radius_sum;
  const double inertia_i = 0.4 * mass_i * radius_i * radius_i;
  const double inv_inertia_sum = 1.0 / inertia_i + (wall ? 0.0 : 1.0 / (0.4 * mass_j * radius_j * radius_j));
  // derived products
  c.hertz = 4.0 / 3.0 * c.e_star;
  c.damping_base = 6.0 * c.m_star * c.e_star;
  c.damping_t_factor = c.damping_t * std::sqrt(8.0 / (6.0 * c.mindlin));
  c.slip_factor = c.sliding * c.mindlin;
  c.rolling_factor = c.rolling * c.r_star;
  // a hair under the torque that stops the spin in exactly one step: at that
  // torque the two half kicks of velocity Verlet land on zero, and rounding
  // could land just past it, reversing the spin by a few ulp
  c.spin_cap = kSpinCapMargin / (dt * inv_inertia_sum);
  return c;
}

}  // namespace screwdem

namespace screwdem {
namespace {

// the collision in units where the impact speed, the largest-overlap scale and
// the Hertz time are 1: x'' = -x^(3/2) - a x^(1/4) x', x(0) = 0, x'(0) = 1,
// with a = c_n sqrt(4.5) whatever the sizes, masses and speed (Tsuji's model
// keeps restitution independent of speed); returns the rebound speed
double dimensionless_restitution(double c_n) {
  const double a = c_n * std::sqrt(4.5);
  auto accel = [a](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -xp * std::sqrt(xp) - a * std::sqrt(std::sqrt(xp)) * v;
  };
  double x = 0, v = 1;
  const double h = 1e-4;
  for (int k = 0; k < 200000; ++k) {
    // classical Runge-Kutta on (x, v)
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double nx = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double nv = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (nx <= 0 && k > 0) return -(v + (nv - v) * x / (x - nx));  // interpolate the release
    x = nx;
    v = nv;
  }
  return 0.0;  // the overdamped contact never releases
}

}  // namespace

double restitution_of_damping(double c_n) { return dimensionless_restitution(c_n); }

double damping_for_restitution(double e) {
  if (e >= 1.0) return 0.0;
  // restitution falls monotonically with c_n: bisect
  double lo = 0.0, hi = 2.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (dimensionless_restitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace screwdem
