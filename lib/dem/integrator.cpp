#include "dem/integrator.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "dem/sinks.h"

namespace screwdem {
namespace {

// v += dt/2 (F/m + g), w += dt/2 T/I for particle i
template <bool Gravity>
inline void half_kick(Particles& p, std::size_t i, double half, const Vec3& g) {
  Vec3 a = p.force[i] * p.inv_mass[i];
  if constexpr (Gravity) a += g;
  p.velocity[i] += half * a;
  p.angular_velocity[i] += (half * p.inv_inertia[i]) * p.torque[i];
}

template <bool Gravity>
DriftResult kick_drift_impl(const Scene& scene, Particles& p, const ThreadRanges& r) {
  const double dt = scene.dt, half = 0.5 * dt;
  const Vec3 g = scene.gravity;
  double max_d2 = 0;
  double check = 0;  // non-finite if any position or velocity is
  std::size_t leaving = 0;
#pragma omp parallel num_threads(r.threads()) reduction(max : max_d2) reduction(+ : check, leaving)
  {
    const int t = omp_get_thread_num();
    for (std::size_t i = r.lo(t); i < r.hi(t); ++i) {
      half_kick<Gravity>(p, i, half, g);
      p.position[i] += dt * p.velocity[i];
      max_d2 = std::max(max_d2, (p.position[i] - p.position_at_rebuild[i]).squaredNorm());
      check += 0.0 * (p.position[i].sum() + p.velocity[i].sum() + p.angular_velocity[i].sum());
      leaving += leaves(scene, p.position[i]) ? 1 : 0;
    }
  }
  return {max_d2, std::isfinite(check), leaving};
}

template <bool Gravity>
bool kick_impl(const Scene& scene, Particles& p, std::size_t lo, std::size_t hi) {
  const double half = 0.5 * scene.dt;
  const Vec3 g = scene.gravity;
  double check = 0;  // non-finite if any velocity is
  for (std::size_t i = lo; i < hi; ++i) {
    half_kick<Gravity>(p, i, half, g);
    check += 0.0 * (p.velocity[i].sum() + p.angular_velocity[i].sum());
  }
  return std::isfinite(check);
}

}  // namespace

DriftResult kick_drift(const Scene& scene, Particles& p, const ThreadRanges& ranges, int threads) {
  const int nt = std::max(1, threads);
  const bool fits = ranges.fit(p.size(), nt);
  const ThreadRanges even = fits ? ThreadRanges{} : even_ranges(p.size(), nt);
  const ThreadRanges& r = fits ? ranges : even;
  return scene.effects.gravity ? kick_drift_impl<true>(scene, p, r)
                               : kick_drift_impl<false>(scene, p, r);
}

bool kick(const Scene& scene, Particles& p, std::size_t lo, std::size_t hi) {
  return scene.effects.gravity ? kick_impl<true>(scene, p, lo, hi)
                               : kick_impl<false>(scene, p, lo, hi);
}

}  // namespace screwdem
