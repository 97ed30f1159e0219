#include "dem/integrator.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "dem/sinks.h"

namespace screwdem {
namespace {

// What a kick reads and writes, the arrays' addresses held in locals: the
// stores to the velocities could otherwise change the vectors' own
// pointers, as far as the compiler can tell, and it loaded them again for
// every particle (a seventh of the drift's instructions).
struct KickArrays {
  explicit KickArrays(Particles& p)
      : force(p.force.data()),
        torque(p.torque.data()),
        inv_mass(p.inv_mass.data()),
        inv_inertia(p.inv_inertia.data()),
        velocity(p.velocity.data()),
        spin(p.angular_velocity.data()) {}
  const Vec3* force;
  const Vec3* torque;
  const double* inv_mass;
  const double* inv_inertia;
  Vec3* velocity;
  Vec3* spin;

  // v += dt/2 (F/m + g), w += dt/2 T/I for particle i
  template <bool Gravity>
  void half_kick(std::size_t i, double half, const Vec3& g) const {
    Vec3 a = force[i] * inv_mass[i];
    if constexpr (Gravity) a += g;
    velocity[i] += half * a;
    spin[i] += (half * inv_inertia[i]) * torque[i];
  }
};

template <bool Gravity>
DriftResult kick_drift_impl(const Scene& scene, Particles& p, const ThreadRanges& r) {
  const double dt = scene.dt, half = 0.5 * dt;
  const Vec3 g = scene.gravity;
  double max_d2 = 0;
  // non-finite if any position, velocity or spin is: a non-finite velocity
  // makes the position so, and that its displacement
  double check = 0;
  std::size_t leaving = 0;
#pragma omp parallel num_threads(r.threads()) reduction(max : max_d2) reduction(+ : check, leaving)
  {
    const int t = omp_get_thread_num();
    const KickArrays k(p);
    const Leaves leaves(scene);
    Vec3* const position = p.position.data();
    const Vec3* const position_at_rebuild = p.position_at_rebuild.data();
    const std::size_t lo = r.lo(t), hi = r.hi(t);
    for (std::size_t i = lo; i < hi; ++i) {
      k.half_kick<Gravity>(i, half, g);
      position[i] += dt * k.velocity[i];
      const double d2 = (position[i] - position_at_rebuild[i]).squaredNorm();
      max_d2 = std::max(max_d2, d2);
      check += d2 + 0.0 * k.spin[i].sum();
      leaving += leaves(position[i]) ? 1 : 0;
    }
  }
  return {max_d2, std::isfinite(check), leaving};
}

template <bool Gravity>
bool kick_impl(const Scene& scene, Particles& p, std::size_t lo, std::size_t hi) {
  const double half = 0.5 * scene.dt;
  const Vec3 g = scene.gravity;
  const KickArrays k(p);
  double check = 0;  // non-finite if any velocity is
  for (std::size_t i = lo; i < hi; ++i) {
    k.half_kick<Gravity>(i, half, g);
    check += 0.0 * (k.velocity[i].sum() + k.spin[i].sum());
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
