#include "dem/integrator.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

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
DriftResult kick_drift_impl(Particles& p, double dt, const Vec3& g, const ThreadRanges& r) {
  const double half = 0.5 * dt;
  double max_d2 = 0;
  double check = 0;  // non-finite if any position or velocity is
#pragma omp parallel num_threads(r.threads()) reduction(max : max_d2) reduction(+ : check)
  {
    const int t = omp_get_thread_num();
    for (std::size_t i = r.lo(t); i < r.hi(t); ++i) {
      half_kick<Gravity>(p, i, half, g);
      p.position[i] += dt * p.velocity[i];
      max_d2 = std::max(max_d2, (p.position[i] - p.position_at_rebuild[i]).squaredNorm());
      check += 0.0 * (p.position[i].sum() + p.velocity[i].sum() + p.angular_velocity[i].sum());
    }
  }
  return {max_d2, std::isfinite(check)};
}

template <bool Gravity>
bool kick_impl(Particles& p, double dt, const Vec3& g, const ThreadRanges& r) {
  const double half = 0.5 * dt;
  double check = 0;  // non-finite if any velocity is
#pragma omp parallel num_threads(r.threads()) reduction(+ : check)
  {
    const int t = omp_get_thread_num();
    for (std::size_t i = r.lo(t); i < r.hi(t); ++i) {
      half_kick<Gravity>(p, i, half, g);
      check += 0.0 * (p.velocity[i].sum() + p.angular_velocity[i].sum());
    }
  }
  return std::isfinite(check);
}

// the caller's ranges, or even ones where they do not fit (the particles
// changed since the force stage set them)
const ThreadRanges& usable(const ThreadRanges& r, std::size_t n, int threads,
                           ThreadRanges& fallback) {
  const int nt = std::max(1, threads);
  if (r.fit(n, nt)) return r;
  fallback = even_ranges(n, nt);
  return fallback;
}

}  // namespace

DriftResult kick_drift(Particles& p, double dt, const Vec3& gravity, bool with_gravity,
                       const ThreadRanges& ranges, int threads) {
  ThreadRanges fallback;
  const ThreadRanges& r = usable(ranges, p.size(), threads, fallback);
  return with_gravity ? kick_drift_impl<true>(p, dt, gravity, r)
                      : kick_drift_impl<false>(p, dt, gravity, r);
}

bool kick(Particles& p, double dt, const Vec3& gravity, bool with_gravity,
          const ThreadRanges& ranges, int threads) {
  ThreadRanges fallback;
  const ThreadRanges& r = usable(ranges, p.size(), threads, fallback);
  return with_gravity ? kick_impl<true>(p, dt, gravity, r) : kick_impl<false>(p, dt, gravity, r);
}

}  // namespace screwdem
