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

TEST_CASE("a cell's forward runs are its 13 forward cells in linear order", "[neighbours]") {
  // grids one, two and several cells wide, so that every face cuts a row
  for (const Vec3& size : {Vec3(0.05, 0.04, 0.03), Vec3(0.01, 0.04, 0.03), Vec3(0.05, 0.01, 0.01),
                          Vec3(0.02, 0.02, 0.05)}) {
    CellGrid binned(Aabb{Vec3::Zero(), size}, 0.01);
    Random rng(7);
    std::vector<Vec3> positions(400);
    for (Vec3& x : positions) x = rng.uniform(Vec3::Zero(), size);
    binned.bin(positions);
    const auto& start = binned.start();
    const Int3 dims = binned.dims();
    for (std::uint32_t c = 0; c < binned.cell_count(); ++c) {
      // the reference: each of the 13 offsets after c in linear order, inside the grid
      std::vector<std::uint32_t> expected;
      const Int3 cc = binned.coords(c);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (!(dz > 0 || (dz == 0 && (dy > 0 || (dy == 0 && dx > 0))))) continue;
            const Int3 nc = cc + Int3(dx, dy, dz);
            if (!binned.inside(nc)) continue;
            const std::uint32_t l = binned.linear(nc);
            REQUIRE(l > c);
            for (std::uint32_t k = start[l]; k < start[l + 1]; ++k) expected.push_back(k);
          }
      CellGrid::Run runs[5];
      const int n = binned.forward_runs(c, runs);
      std::vector<std::uint32_t> got;
      for (int r = 0; r < n; ++r)
        for (std::uint32_t k = runs[r].from; k < runs[r].to; ++k) got.push_back(k);
      INFO("grid " << dims.transpose() << ", cell " << c << " at " << cc.transpose());
      REQUIRE(n <= 5);
      CHECK(got == expected);
    }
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

// 50 particles on the floor of a box, in lists with a distinct history in
// every pair and wall slot: f(lower id, higher id) as the lower id's, and
// g(id) against the floor
// the two sizes with friction, in a box wall
Scene friction_in_a_box() {
  test::TestEffects fx;
  fx.friction = true;
  return test::make_scene(
      fx, kTwoSizes + "[[walls]]\nname = \"box\"\nmaterial = \"glass\"\nshape = \"box\"\n"
                      "min = [0, 0, 0]\nmax = [0.05, 0.04, 0.03]\n");
}

State listed_bed(const Scene& scene, CellGrid& grid, int layers = 1) {
  State state;
  for (int k = 0; k < 50 * layers; ++k)
    add_particle(scene, state, 0,
                 Vec3(0.002 + 0.0039 * (k % 10), 0.01 + 0.0039 * (k / 10 % 5),
                      0.0021 + 0.0039 * (k / 50)),
                 Vec3::Zero());
  update_neighbours(scene, state, grid, 1);
  const Particles& p = state.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = state.pairs.offset[i]; k < state.pairs.offset[i + 1]; ++k) {
      const std::uint64_t a = p.id[i], b = p.id[state.pairs.partner[k]];
      const Vec3 h = 1e-9 * Vec3(double(std::min(a, b)), double(std::max(a, b)), 1.0);
      state.pairs.history[k] = a < b ? h : Vec3(-h);
    }
    for (std::uint32_t k = state.walls.offset[i]; k < state.walls.offset[i + 1]; ++k)
      state.walls.history[k] = 1e-9 * Vec3(double(p.id[i]), 0.0, double(state.walls.part[k] + 1));
  }
  return state;
}

}  // namespace

TEST_CASE(
    "histories go through removals, insertions and a rebuild by slot as they do by id, bit for bit",
    "[neighbours]") {
  // steps track removals and insertions (State::list_slot) and the rebuild
  // reads the old lists through the slot map; the id-keyed carry of a
  // detached state is the reference
  const Scene scene = friction_in_a_box();
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  const State bed = listed_bed(scene, grid);
  REQUIRE(bed.walls.part.size() >= 50);
  std::vector<char> remove(bed.particles.size(), 0);
  remove[7] = remove[23] = 1;
  auto come_and_go = [&](State& s, bool detach_first, bool detach_after_removal) {
    if (detach_first) detach_contacts(scene, s);
    track_removed_particles(s, remove);
    s.particles.remove_flagged(remove);
    if (detach_after_removal) detach_contacts(scene, s);  // lists numbered before the removal
    add_particle(scene, s, 0, Vec3(0.02, 0.005, 0.0021), Vec3::Zero());
    s.max_displacement2 = 0;
    REQUIRE(update_neighbours(scene, s, grid, 2));
  };
  State by_id = bed, by_slot = bed, stale_detach = bed;
  come_and_go(by_id, true, false);
  come_and_go(by_slot, false, false);
  come_and_go(stale_detach, false, true);
  CHECK(by_slot.list_slot.empty());
  for (const State* s : {&by_slot, &stale_detach}) {
    CHECK(s->particles.id == by_id.particles.id);
    CHECK(s->pairs.offset == by_id.pairs.offset);
    CHECK(s->pairs.partner == by_id.pairs.partner);
    CHECK(s->walls.part == by_id.walls.part);
    CHECK(s->pairs.history == by_id.pairs.history);
    CHECK(s->walls.history == by_id.walls.history);
  }
  // and both are the histories written, with the new particle's at zero
  const Particles& p = by_slot.particles;
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = by_slot.pairs.offset[i]; k < by_slot.pairs.offset[i + 1]; ++k) {
      const std::uint64_t a = p.id[i], b = p.id[by_slot.pairs.partner[k]];
      const Vec3 h = 1e-9 * Vec3(double(std::min(a, b)), double(std::max(a, b)), 1.0);
      const Vec3 want = a == 50 || b == 50 ? Vec3(Vec3::Zero()) : (a < b ? h : Vec3(-h));
      CHECK(by_slot.pairs.history[k] == want);
      nonzero += want.isZero(0.0) ? 0 : 1;
    }
    for (std::uint32_t k = by_slot.walls.offset[i]; k < by_slot.walls.offset[i + 1]; ++k) {
      const Vec3 want = p.id[i] == 50 ? Vec3(Vec3::Zero())
                                      : Vec3(1e-9 * Vec3(double(p.id[i]), 0.0, double(by_slot.walls.part[k] + 1)));
      CHECK(by_slot.walls.history[k] == want);
    }
  }
  CHECK(nonzero > 50);
}

TEST_CASE("a rebuild refuses lists that do not match the particles", "[neighbours]") {
  test::TestEffects fx;
  fx.friction = true;
  const Scene scene = test::make_scene(fx, kTwoSizes);
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  State state = listed_bed(scene, grid);
  std::vector<char> remove(state.particles.size(), 0);
  remove[3] = 1;
  state.particles.remove_flagged(remove);  // untracked
  state.rebuild_needed = true;
  CHECK_THROWS_WITH(update_neighbours(scene, state, grid, 1),
                    Catch::Contains("contact lists do not match the particles"));
}

namespace {

// a loose lattice of 4 mm particles collapsing under gravity with every
// effect on, for `time` s, with the neighbour skin `skin` (m)
// the bed's particles after `time`, and the list rebuilds it took
struct Collapsed {
  Particles particles;
  std::uint64_t rebuilds = 0;
};
Collapsed collapse_with_skin(double skin, double time) {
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
  return {sim.state().particles, sim.state().rebuilds};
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
  const Collapsed thin = collapse_with_skin(1e-4, 0.01), thick = collapse_with_skin(8e-4, 0.01);
  // the skins did change the rebuilds: a thin one rebuilds far more often
  INFO(thin.rebuilds << " rebuilds with the 0.1 mm skin, " << thick.rebuilds << " with 0.8 mm");
  CHECK(thin.rebuilds > 2 * thick.rebuilds);
  const Particles& a = thin.particles;
  const Particles& b = thick.particles;
  REQUIRE(a.size() == b.size());
  std::vector<std::size_t> at(a.size() + 1);
  for (std::size_t i = 0; i < b.size(); ++i) at[b.id[i]] = i;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, (a.position[i] - b.position[at[a.id[i]]]).norm());
  INFO("largest difference of a particle's position between the skins: " << worst << " m");
  CHECK(worst < 1e-9);
}

TEST_CASE("a rebuild keeps each wall entry's free travel through removals and insertions",
          "[neighbours]") {
  // a miss's free travel ([neighbours] wall_free_travel) bounds the distance
  // to the part, whatever the lists: the rebuild carries it by particle and
  // part, so the step after a rebuild need not query every wall again
  const Scene scene = friction_in_a_box();
  REQUIRE(scene.wall_free_travel);
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  State state = listed_bed(scene, grid);
  // a distinct room and anchor in every wall slot, keyed by id and part
  auto room = [](std::uint64_t id, std::uint32_t part) { return 1e-4 * double(id + 1) + 1e-7 * part; };
  auto anchor = [](std::uint64_t id, std::uint32_t part) { return Vec3(double(id), double(part), 1.0); };
  WallList& w = state.walls;
  w.free_travel.assign(w.part.size(), 0.0);
  w.anchor.assign(w.part.size(), Vec3::Zero());
  for (std::size_t i = 0; i < state.particles.size(); ++i)
    for (std::uint32_t k = w.offset[i]; k < w.offset[i + 1]; ++k) {
      w.free_travel[k] = room(state.particles.id[i], w.part[k]);
      w.anchor[k] = anchor(state.particles.id[i], w.part[k]);
    }
  std::vector<char> remove(state.particles.size(), 0);
  remove[7] = remove[23] = 1;
  State detached = state;
  track_removed_particles(state, remove);
  state.particles.remove_flagged(remove);
  add_particle(scene, state, 0, Vec3(0.02, 0.005, 0.0021), Vec3::Zero());
  state.rebuild_needed = true;
  REQUIRE(update_neighbours(scene, state, grid, 2));

  const Particles& p = state.particles;
  REQUIRE(state.walls.free_travel.size() == state.walls.part.size());
  REQUIRE(state.walls.anchor.size() == state.walls.part.size());
  std::size_t carried = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = state.walls.offset[i]; k < state.walls.offset[i + 1]; ++k) {
      // the particle inserted since has no room yet: its first step queries
      const bool inserted = p.id[i] == 50;
      CHECK(state.walls.free_travel[k] == (inserted ? 0.0 : room(p.id[i], state.walls.part[k])));
      CHECK(state.walls.anchor[k] ==
            (inserted ? Vec3(Vec3::Zero()) : anchor(p.id[i], state.walls.part[k])));
      carried += inserted ? 0 : 1;
    }
  CHECK(carried >= 48);

  // a detached state (lists dropped) has nothing to carry: every wall is queried
  detach_contacts(scene, detached);
  REQUIRE(update_neighbours(scene, detached, grid, 2));
  CHECK(detached.walls.free_travel.empty());
}

TEST_CASE("a rebuild's lists, histories and free travels do not depend on the owners' ranges",
          "[neighbours]") {
  // each thread sorts and lists the slots it owns in the force stage
  // (update_neighbours' owners), helped by the others when it is done: the
  // result must be that of one thread, whatever the ranges
  // 7 layers of 50: several chunks to each range, so that helpers take
  // some from the back
  const Scene scene = friction_in_a_box();
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  State bed = listed_bed(scene, grid, 7);
  WallList& w = bed.walls;
  w.free_travel.assign(w.part.size(), 0.0);
  w.anchor.assign(w.part.size(), Vec3::Zero());
  for (std::size_t k = 0; k < w.part.size(); ++k) {
    w.free_travel[k] = 1e-5 * double(k + 1);
    w.anchor[k] = Vec3(double(k), 1.0, 2.0);
  }
  // positions swapped end for end, so that the sort moves every particle
  // across the ranges (the pairs still near keep their histories)
  auto& x = bed.particles.position;
  for (std::size_t k = 0; k < x.size() / 2; ++k) std::swap(x[k], x[x.size() - 1 - k]);
  bed.rebuild_needed = true;
  State one = bed;
  REQUIRE(update_neighbours(scene, one, grid, 1));
  // histories carried, not only zeros, so that an entry left unwritten shows
  const auto carried = std::count_if(one.pairs.history.begin(), one.pairs.history.end(),
                                     [](const Vec3& h) { return !h.isZero(0.0); });
  REQUIRE(carried > 200);
  const std::size_t n = bed.particles.size();
  const std::pair<int, ThreadRanges> cases[] = {
      {2, ThreadRanges{{0, 17, n}}},
      {2, ThreadRanges{{0, n, n}}},         // one range empty
      {3, ThreadRanges{{0, 1, 2, n}}},      // one thread holds nearly all
      {2, ThreadRanges{{0, 10, 20}}},       // does not fit the particles: even ranges
      {3, ThreadRanges{{0, 25, n}}},        // nor the threads
      {4, ThreadRanges{{0, 50, 10, 30, n}}},  // out of order: even ranges
  };
  for (const auto& [threads, owners] : cases) {
    State s = bed;
    REQUIRE(update_neighbours(scene, s, grid, threads, owners));
    CHECK(s.particles.id == one.particles.id);
    CHECK(s.particles.position == one.particles.position);
    CHECK(s.particles.position_at_rebuild == one.particles.position);
    CHECK(s.pairs.offset == one.pairs.offset);
    CHECK(s.pairs.partner == one.pairs.partner);
    CHECK(s.pairs.history == one.pairs.history);
    CHECK(s.walls.offset == one.walls.offset);
    CHECK(s.walls.part == one.walls.part);
    CHECK(s.walls.history == one.walls.history);
    CHECK(s.walls.free_travel == one.walls.free_travel);
    CHECK(s.walls.anchor == one.walls.anchor);
  }
}

TEST_CASE("the lists survive the last particle leaving and a later fill lists as usual",
          "[neighbours]") {
  // an emptied bin: every particle discharged in one step; the empty slot
  // list must not be mistaken for lists that still hold the old particles
  const Scene scene = friction_in_a_box();
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  for (const bool rebuild_before_refill : {true, false}) {
    State state = listed_bed(scene, grid);
    REQUIRE(!state.pairs.partner.empty());
    const std::vector<char> all(state.particles.size(), 1);
    track_removed_particles(state, all);
    state.particles.remove_flagged(all);
    REQUIRE(state.particles.size() == 0);
    if (rebuild_before_refill) {
      REQUIRE(update_neighbours(scene, state, grid, 2));
      CHECK(state.pairs.offset == std::vector<std::uint32_t>{0});
      CHECK(state.walls.offset == std::vector<std::uint32_t>{0});
    }
    // refill: two touching particles near the floor are listed with each other and the box
    add_particle(scene, state, 0, Vec3(0.02, 0.02, 0.0021), Vec3::Zero());
    add_particle(scene, state, 0, Vec3(0.0239, 0.02, 0.0021), Vec3::Zero());
    REQUIRE(update_neighbours(scene, state, grid, 2));
    CHECK(id_pairs(state.pairs, state.particles) ==
          id_pairs(brute_force_pairs(scene, state), state.particles));
    CHECK(state.pairs.partner.size() == 1);
    CHECK(state.walls.part.size() >= 2);
  }
}

TEST_CASE("a domain of too many cells is refused with its extent and what to give",
          "[neighbours]") {
  // one particle far out once stretched the derived domain, and the message
  // named neither the domain nor the key that bounds it
  const Aabb far{Vec3(0, 0, 0), Vec3(1e15, 0.1, 0.1)};
  CHECK_THROWS_WITH(CellGrid(far, 0.0044),
                    Catch::Contains("to (1e+15, 0.1, 0.1) m") && Catch::Contains("along x") &&
                        Catch::Contains("give [domain] min and max"));
  CHECK_NOTHROW(CellGrid(Aabb{Vec3(0, 0, 0), Vec3(1, 0.1, 0.1)}, 0.0044));
}
