// Cell + Verlet lists against brute force, and history carried over rebuilds.
#include <catch2/catch.hpp>
#include <set>

#include "core/random.h"
#include "dem/neighbours.h"
#include "dem/simulation.h"
#include "dem/sources.h"
#include "support.h"

using namespace screwdem;

namespace {

std::set<std::pair<std::uint64_t, std::uint64_t>> id_pairs(const PairList& l, const Particles& p) {
  std::set<std::pair<std::uint64_t, std::uint64_t>> s;
  for (std::size_t i = 0; i + 1 < l.offset.size(); ++i)
    for (std::uint32_t k = l.offset[i]; k < l.offset[i + 1]; ++k) {
      const auto a = p.id[i], b = p.id[l.partner[k]];
      s.insert({std::min(a, b), std::max(a, b)});
    }
  return s;
}

// two sizes so that unlike pairs and the largest reach are both exercised
const std::string kTwoSizes =
    "[[particle_types]]\nname = \"big\"\nmaterial = \"glass\"\ndiameter = 0.006\n"
    "[domain]\nmin = [0, 0, 0]\nmax = [0.05, 0.04, 0.03]\n"
    "[contact]\ncohesion = 2\n";

}  // namespace

TEST_CASE("neighbour lists equal brute force on random configurations", "[neighbours]") {
  test::TestEffects fx;
  fx.cohesion = fx.friction = true;
  const Scene scene = test::make_scene(fx, kTwoSizes);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    State state;
    Random rng(seed);
    for (int k = 0; k < 1500; ++k)
      add_particle(scene, state, k % 3 == 0 ? 1 : 0, rng.uniform(scene.domain.lo, scene.domain.hi),
                   Vec3::Zero());
    CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
    REQUIRE(update_neighbours(scene, state, grid, 2));
    const auto fast = id_pairs(state.pairs, state.particles);
    const auto slow = id_pairs(brute_force_pairs(scene, state), state.particles);
    CHECK(fast.size() > 1000);
    CHECK(fast == slow);
    // every partner index is after its particle (half list)
    for (std::size_t i = 0; i + 1 < state.pairs.offset.size(); ++i)
      for (std::uint32_t k = state.pairs.offset[i]; k < state.pairs.offset[i + 1]; ++k)
        CHECK(state.pairs.partner[k] > i);
    // move everything and rebuild again
    for (auto& x : state.particles.position)
      x += 0.002 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    for (auto& x : state.particles.position)
      x = x.cwiseMax(scene.domain.lo).cwiseMin(scene.domain.hi);
    state.rebuild_needed = true;
    update_neighbours(scene, state, grid, 1);
    CHECK(id_pairs(state.pairs, state.particles) ==
          id_pairs(brute_force_pairs(scene, state), state.particles));
  }
}

TEST_CASE("a rebuild happens only when a particle has moved half the skin", "[neighbours]") {
  test::TestEffects fx;
  const Scene scene = test::make_scene(fx, kTwoSizes);
  State state;
  add_particle(scene, state, 0, Vec3(0.01, 0.01, 0.01), Vec3::Zero());
  add_particle(scene, state, 0, Vec3(0.015, 0.01, 0.01), Vec3::Zero());
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  REQUIRE(update_neighbours(scene, state, grid, 1));
  state.max_displacement2 = 0.49 * 0.25 * scene.skin * scene.skin;
  CHECK_FALSE(update_neighbours(scene, state, grid, 1));
  state.max_displacement2 = 0.26 * scene.skin * scene.skin;
  CHECK(update_neighbours(scene, state, grid, 1));
}

TEST_CASE("tangential history survives rebuilds, reordering and removal of other particles",
          "[neighbours]") {
  test::TestEffects fx;
  fx.friction = true;
  const Scene scene = test::make_scene(fx, kTwoSizes);
  State state;
  for (int k = 0; k < 50; ++k)
    add_particle(scene, state, 0, Vec3(0.002 + 0.0039 * (k % 10), 0.01 + 0.0039 * (k / 10), 0.01),
                 Vec3::Zero());
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  update_neighbours(scene, state, grid, 1);
  // write a distinct history into every slot, keyed by the ids
  auto value = [](std::uint64_t a, std::uint64_t b) -> Vec3 {
    return 1e-9 * Vec3(double(std::min(a, b)), double(std::max(a, b)), 1.0);
  };
  const Particles& p = state.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = state.pairs.offset[i]; k < state.pairs.offset[i + 1]; ++k)
      state.pairs.history[k] = value(p.id[i], p.id[state.pairs.partner[k]]);
  // shuffle positions order by removing a particle and forcing a rebuild
  detach_contacts(scene, state);
  std::vector<char> remove(state.particles.size(), 0);
  remove[7] = 1;
  state.particles.remove_flagged(remove);
  update_neighbours(scene, state, grid, 2);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = state.pairs.offset[i]; k < state.pairs.offset[i + 1]; ++k) {
      CHECK(state.pairs.history[k] == value(p.id[i], p.id[state.pairs.partner[k]]));
      ++checked;
    }
  CHECK(checked > 50);
}

namespace {

// a loose lattice of 4 mm particles collapsing under gravity with every
// effect on, for `time` s, with the neighbour skin `skin` (m)
Particles collapse_with_skin(double skin, double time) {
  test::TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = fx.cohesion = true;
  const Scene scene = test::make_scene(
      fx, "[contact]\ncohesion = 5\n[neighbours]\nskin = " + std::to_string(skin) +
              "\n[[walls]]\nname = \"bin\"\nmaterial = \"glass\"\nshape = \"box\"\n"
              "min = [0, 0, 0]\nmax = [0.041, 0.041, 0.1]\n");
  Simulation sim(scene, 1);
  Random rng(7);
  for (int k = 0; k < 1000; ++k) {
    const int ix = k % 10, iy = (k / 10) % 10, iz = k / 100;
    const Vec3 shake(rng.uniform(-1, 1), rng.uniform(-1, 1), 0);
    sim.add_particle(
        0, Vec3(0.0025 + 0.004 * ix, 0.0025 + 0.004 * iy, 0.002 + 0.004 * iz) + 2e-4 * shake,
        Vec3::Zero());
  }
  sim.refresh();
  while (sim.state().time < time) sim.step();
  return sim.state().particles;
}

}  // namespace

TEST_CASE(
    "the skin changes the rebuilds, not the result: histories keep their sign when a pair is "
    "listed the other way",
    "[neighbours]") {
  // every skin finds every contact, so runs differ only by the rounding of
  // sums in another order (1e-14 m here). A tangential history carried
  // across a rebuild without turning its sign when the pair's order in the
  // half list flips reversed friction forces: 0.5 mm apart after 0.01 s
  const Particles a = collapse_with_skin(1e-4, 0.01), b = collapse_with_skin(8e-4, 0.01);
  REQUIRE(a.size() == b.size());
  std::vector<std::size_t> at(a.size() + 1);
  for (std::size_t i = 0; i < b.size(); ++i) at[b.id[i]] = i;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, (a.position[i] - b.position[at[a.id[i]]]).norm());
  INFO("largest difference of a particle's position between the skins: " << worst << " m");
  CHECK(worst < 1e-9);
}
