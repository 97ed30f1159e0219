#include "dem/integrator.h"

#include <algorithm>
#include <cmath>

namespace screwdem {
namespace {

template <bool Gravity>
DriftResult kick_drift_impl(Particles& p, double dt, const Vec3& g, int threads) {
  const std::size_t n = p.size();
  const double half = 0.5 * dt;
  double max_d2 = 0;
  double check = 0;  // non-finite if any position or velocity is
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : max_d2) \
    reduction(+ : check)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 a = p.force[i] * p.inv_mass[i];
    if constexpr (Gravity) a += g;
    p.velocity[i] += half * a;
    p.angular_velocity[i] += (half * p.inv_inertia[i]) * p.torque[i];
    p.position[i] += dt * p.velocity[i];
    max_d2 = std::max(max_d2, (p.position[i] - p.position_at_rebuild[i]).squaredNorm());
    check += 0.0 * (p.position[i].sum() + p.velocity[i].sum() + p.angular_velocity[i].sum());
  }
  return {max_d2, std::isfinite(check)};
}

template <bool Gravity>
bool kick_impl(Particles& p, double dt, const Vec3& g, int threads) {
  const std::size_t n = p.size();
  const double half = 0.5 * dt;
  double check = 0;  // non-finite if any velocity is
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : check)
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 a = p.force[i] * p.inv_mass[i];
    if constexpr (Gravity) a += g;
    p.velocity[i] += half * a;
    p.angular_velocity[i] += (half * p.inv_inertia[i]) * p.torque[i];
    check += 0.0 * (p.velocity[i].sum() + p.angular_velocity[i].sum());
  }
  return std::isfinite(check);
}

}  // namespace

DriftResult kick_drift(Particles& p, double dt, const Vec3& gravity, bool with_gravity,
                       int threads) {
  return with_gravity ? kick_drift_impl<true>(p, dt, gravity, threads)
                      : kick_drift_impl<false>(p, dt, gravity, threads);
}

bool kick(Particles& p, double dt, const Vec3& gravity, bool with_gravity, int threads) {
  return with_gravity ? kick_impl<true>(p, dt, gravity, threads)
                      : kick_impl<false>(p, dt, gravity, threads);
}

}  // namespace screwdem
