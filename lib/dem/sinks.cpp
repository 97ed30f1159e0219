#include "dem/sinks.h"

#include <algorithm>
#include <cstdio>

#include "dem/neighbours.h"

namespace screwdem {

std::size_t remove_particles(const Scene& scene, State& state, std::size_t leaving) {
  // most steps remove nothing
  if (leaving == 0) return 0;
  Particles& p = state.particles;
  const std::size_t n = p.size();

  std::vector<char> remove(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.position[i];
    for (std::size_t o = 0; o < scene.outlets.size() && !remove[i]; ++o) {
      if (!scene.outlets[o].region.contains(x)) continue;
      remove[i] = 1;
      state.discharges.push_back({p.id[i], state.time, static_cast<int>(o), p.mass[i]});
      ++state.ledger.discharged;
    }
    if (!remove[i] && !scene.domain.contains(x)) {
      remove[i] = 1;
      if (state.ledger.lost < 10)
        std::fprintf(stderr,
                     "warning: particle %llu left the domain at t = %.6f s, step %llu, at "
                     "(%.5g, %.5g, %.5g) m; removed (a wall leaks or the domain is too small)\n",
                     static_cast<unsigned long long>(p.id[i]), state.time,
                     static_cast<unsigned long long>(state.step), x.x(), x.y(), x.z());
      ++state.ledger.lost;
    }
  }
  const auto removed = static_cast<std::size_t>(std::count(remove.begin(), remove.end(), 1));
  track_removed_particles(state, remove);
  p.remove_flagged(remove);
  state.rebuild_needed = true;
  return removed;
}

}  // namespace screwdem
