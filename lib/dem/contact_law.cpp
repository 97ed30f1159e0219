#include "dem/contact_law.h"

#include <array>
#include <utility>

namespace screwdem {
namespace {

template <class Law>
void derive_law(const PairInput& in, PairCoefficients& c) {
  Law::derive(in, c, c);
  if constexpr (Law::acts_across_gap) c.gap = std::max(c.gap, Law::gap(c));
}

template <class... Laws>
void derive_laws(const PairInput& in, PairCoefficients& c, LawList<Laws...>) {
  (derive_law<Laws>(in, c), ...);
}

template <std::size_t... I>
constexpr std::array<bool, sizeof...(I)> history_table(std::index_sequence<I...>) {
  return {ContactModel<EffectSet<static_cast<int>(I)>>::keeps_history...};
}

}  // namespace

PairCoefficients pair_coefficients(const Material& a, const Material& b, const ContactParameters& p,
                                   double radius_i, double mass_i, double radius_j, double mass_j,
                                   bool cohesion, double weight, double diameter, double dt) {
  const PairInput in{a, b, p, radius_i, mass_i, radius_j, mass_j, cohesion, weight, diameter, dt};
  const bool wall = in.wall();
  PairCoefficients c;
  // geometry: a wall is a partner of infinite radius and mass
  c.r_star = wall ? radius_i : radius_i * radius_j / (radius_i + radius_j);
  c.m_star = wall ? mass_i : mass_i * mass_j / (mass_i + mass_j);
  c.radius_sum = radius_i + radius_j;
  c.arm_i = wall ? 1.0 : radius_i / c.radius_sum;
  c.arm_j = wall ? 0.0 : radius_j / c.radius_sum;
  // each law its own coefficients, and the largest gap any of them acts across
  derive_laws(in, c, ContactLaws{});
  c.reach2 = (c.radius_sum + c.gap) * (c.radius_sum + c.gap);
  return c;
}

bool keeps_history(const Effects& effects) {
  static constexpr auto kTable = history_table(std::make_index_sequence<kEffectCombinations>{});
  return kTable[static_cast<std::size_t>(effects.kernel_index())];
}

}  // namespace screwdem

namespace screwdem {
namespace {

// (normal damping's restitution, law_normal_damping.h)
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
