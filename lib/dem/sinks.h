// The sinks stage: particles leave through outlets (discharged, recorded)
// or, if something leaks, through the domain boundary (lost, warned).
#pragma once

#include <cstddef>
#include <vector>

#include "dem/scene.h"
#include "dem/state.h"

namespace screwdem {

/// Whether a particle centred at x leaves the run: outside the domain or
/// inside an outlet region. Holds copies of the scene's boxes, made once a
/// loop: read through the scene, the boxes were loaded again for every
/// particle of the drift, whose stores to particle data might have changed
/// them as far as the compiler could tell.
class Leaves {
 public:
  explicit Leaves(const Scene& scene) : domain_(scene.domain) {
    for (const Outlet& o : scene.outlets) outlets_.push_back(o.region);
  }
  bool operator()(const Vec3& x) const {
    bool out = !domain_.contains(x);
    for (const Aabb& region : outlets_) out = out || region.contains(x);
    return out;
  }

 private:
  Aabb domain_;
  std::vector<Aabb> outlets_;
};

/// Remove particles whose centre is inside an outlet region (recorded in
/// State::discharges with the time) or outside the domain (counted in
/// ledger.lost, with a warning on stderr for the first few). `leaving` is
/// how many particles Leaves holds for, counted by the drift (the step's
/// first half, each thread over its own particles): 0 returns at once, with
/// no scan. Returns how many were removed.
std::size_t remove_particles(const Scene& scene, State& state, std::size_t leaving);

}  // namespace screwdem
