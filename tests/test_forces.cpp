// Every force kernel (one per combination of effects) against digests of
// its results recorded before the laws were split into parts: a change to
// how the laws are composed, or to how the force and neighbour stages are
// cut into functions, must leave every bit of a run as it was.
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "dem/diagnostics.h"
#include "dem/forces.h"
#include "dem/neighbours.h"
#include "dem/simulation.h"
#include "support.h"

using namespace screwdem;

namespace {

// FNV-1a over the bytes of whole arrays (Vec3 is three packed doubles)
struct Digest {
  std::uint64_t value = 14695981039346656037ull;
  void add_bytes(const void* data, std::size_t size) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < size; ++k) value = (value ^ b[k]) * 1099511628211ull;
  }
  template <class T>
  void add(const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    add_bytes(&n, sizeof n);
    add_bytes(v.data(), v.size() * sizeof(T));
  }
};

// A cohesive bed stirred by a turning shaft in a bin whose floor slot
// drains into an outlet, topped up by a pour: particle and wall contacts
// that form, slide, roll and break, removals and insertions between
// rebuilds, and free travels carried across them. The fill spins, so that
// rolling friction acts without tangential friction too (combinations 4
// and 12 would otherwise give the digests of 0 and 8).
Scene stirred_bed(int combination) {
  test::TestEffects fx;
  fx.gravity = true;
  fx.damping = (combination & 1) != 0;
  fx.friction = (combination & 2) != 0;
  fx.rolling = (combination & 4) != 0;
  fx.cohesion = (combination & 8) != 0;
  const std::string extra =
      "[domain]\nmin = [-0.01, -0.01, -0.03]\nmax = [0.04, 0.04, 0.07]\n"
      "[contact]\ncohesion = 3\ncohesion_range = 0.05\n"
      "[[walls]]\nname = \"bin\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
      "max = [0.03, 0.03, 0.05]\nfloor_slot = { x = [0.019, 0.029], y = [0.010, 0.020] }\n"
      "[[walls]]\nname = \"shaft\"\nmaterial = \"glass\"\nshape = \"solid_cylinder\"\n"
      "start = [0.015, 0.015, 0.0]\nend = [0.015, 0.015, 0.05]\nradius = 0.003\n"
      "motion = { type = \"rotation\", origin = [0.015, 0.015, 0], axis = [0, 0, 1], rpm = 600 }\n"
      "[[fill]]\ntype = \"p\"\nregion = { min = [0.002, 0.002, 0.002], max = [0.028, 0.028, 0.025] "
      "}\n"
      "count = 110\nvelocity = [0.2, -0.1, -0.3]\nangular_velocity = [30, -20, 10]\n"
      "[[fill]]\nname = \"pour\"\ntype = \"p\"\nmethod = \"pour\"\nrate = 4000\nstart_time = "
      "0.005\n"
      "region = { min = [0.002, 0.002, 0.03], max = [0.028, 0.028, 0.045] }\ncount = 60\n"
      "[[outlets]]\nregion = { min = [-0.01, -0.01, -0.03], max = [0.04, 0.04, -0.006] }\n";
  return test::make_scene(fx, extra);
}

struct Digests {
  std::uint64_t run = 0;      // particles after the run on one thread
  std::uint64_t forces = 0;   // the force stage on three threads from that state
  std::uint64_t rebuild = 0;  // lists rebuilt on two threads from that state detached
  std::size_t particles = 0, rebuilds = 0;
  std::size_t particle_contacts = 0, wall_contacts = 0;  // summed over every 100th step
  double time = 0;                                       // s
  std::uint64_t inserted = 0, discharged = 0;
};

Digests digests_of(int combination, int steps) {
  const Scene scene = stirred_bed(combination);
  Simulation sim(scene, 1);
  Digests d;
  for (int k = 1; k <= steps; ++k) {
    sim.step();
    if (k % 100 != 0) continue;
    const ContactCensus census = contact_census(scene, sim.state());
    d.particle_contacts += census.particle_contacts;
    d.wall_contacts += census.wall_contacts;
  }
  const State& end = sim.state();
  const Particles& p = end.particles;
  Digest run;
  run.add(p.id);
  run.add(p.position);
  run.add(p.velocity);
  run.add(p.angular_velocity);
  run.add(p.force);
  run.add(p.torque);
  run.add(end.pairs.partner);
  run.add(end.pairs.history);
  run.add(end.walls.part);
  run.add(end.walls.history);
  run.add(end.body_force);
  run.add(end.body_torque);
  d.run = run.value;

  // the same state's forces on three threads: spills across the ranges
  State state = end;
  ForceWorkspace ws;
  REQUIRE(select_force_kernel(scene.effects)(scene, state, ws, 3, {}));
  Digest forces;
  forces.add(state.particles.force);
  forces.add(state.particles.torque);
  forces.add(state.pairs.history);
  forces.add(state.walls.history);
  forces.add(state.body_force);
  forces.add(state.body_torque);
  d.forces = forces.value;

  // and its lists rebuilt on two threads from the id-keyed carry
  State detached = end;
  detach_contacts(scene, detached);
  CellGrid grid(scene.domain, 2 * scene.max_radius + list_margin(scene));
  tag_wall_parts(scene, grid);
  REQUIRE(update_neighbours(scene, detached, grid, 2));
  Digest rebuild;
  rebuild.add(detached.particles.id);
  rebuild.add(detached.pairs.offset);
  rebuild.add(detached.pairs.partner);
  rebuild.add(detached.pairs.history);
  rebuild.add(detached.walls.offset);
  rebuild.add(detached.walls.part);
  rebuild.add(detached.walls.history);
  d.rebuild = rebuild.value;

  d.particles = p.size();
  d.rebuilds = end.rebuilds;
  d.time = end.time;
  d.inserted = end.ledger.inserted;
  d.discharged = end.ledger.discharged;
  return d;
}

// The build the digests were recorded with: GCC 12, optimised, for a CPU
// with FMA and AVX-512 (the release preset's -O3 -march=native here). The
// compiler's contractions into fused multiply-adds and its choice of
// instructions change the last bits of a run, so another compiler, other
// flags or another CPU may give other digests with nothing wrong; there the
// test prints them (to record anew after an intended numerical change)
// instead of checking them.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12 && defined(__OPTIMIZE__) && \
    defined(NDEBUG) && defined(__FMA__) && defined(__AVX512F__) && !defined(__SANITIZE_ADDRESS__)
constexpr bool kRecordedBuild = true;
#else
constexpr bool kRecordedBuild = false;
#endif

struct Recorded {
  std::uint64_t run, forces, rebuild;
};
// [combination]: bit 0 damping, 1 tangential friction, 2 rolling friction, 3 cohesion
constexpr Recorded kRecorded[kStudyEffectCombinations] = {
    {0x055f40f799215e3full, 0xb07be737b46c0707ull, 0xffee31973c07c404ull},  // 0
    {0x3c63d2c1815424a2ull, 0x14df719522f8c722ull, 0x73ba1b55690f4984ull},  // 1
    {0xa5017121192b6942ull, 0x6566ae495c30d430ull, 0xe14199319395c336ull},  // 2
    {0x2ee176cccde61960ull, 0x95d0cd6468c789faull, 0x5b55313e1d9b755dull},  // 3
    {0x13d9fca2385610cdull, 0xd7cdac7008d32af7ull, 0xffee31973c07c404ull},  // 4
    {0xe590d89a3fb0ded7ull, 0xa19b28f61409e294ull, 0x73ba1b55690f4984ull},  // 5
    {0xd538e21e0ae92cd9ull, 0xc520c0d42121055cull, 0xd15440b1c496fd87ull},  // 6
    {0x9270319378893376ull, 0x91c8c1a0dcf3fa77ull, 0x79dd29da28bc444dull},  // 7
    {0x57b0eaaa17318da0ull, 0x75b0ab21d4e6b91dull, 0x8e020b462c3cc6e7ull},  // 8
    {0x8820ae04444221d3ull, 0x3d5ea7b5739cee8full, 0x5affcf9909f6c2efull},  // 9
    {0x90a1fb7527b41e95ull, 0xe54ebc5cfe33c003ull, 0xdc620e35b73fa2ccull},  // 10
    {0x0818ba2e9f174153ull, 0xaebae17445ffa4f6ull, 0x5192bf96d5fc1e78ull},  // 11
    {0xdb47ec5cd97d8de3ull, 0xfdd08d03dfa35265ull, 0x8e020b462c3cc6e7ull},  // 12
    {0x47c5bd973f0602cfull, 0x1eeb9d3a69304dc0ull, 0x5affcf9909f6c2efull},  // 13
    {0x346a72a4b5ed48e6ull, 0x3228e939765004afull, 0x8ce300aaa3572f19ull},  // 14
    {0xe46b3cd4c92eaeb9ull, 0xdf1351e8d619a984ull, 0xa12675f176ad2986ull},  // 15
};
constexpr int kSteps = 6000;

}  // namespace

TEST_CASE("every effect combination gives the recorded run and forces and lists bit for bit",
          "[forces]") {
  std::ostringstream table;
  bool all_recorded = true;
  for (int combination = 0; combination < kStudyEffectCombinations; ++combination) {
    const Digests d = digests_of(combination, kSteps);
    char line[160];
    std::snprintf(line, sizeof line, "    {0x%016llxull, 0x%016llxull, 0x%016llxull},  // %d\n",
                  static_cast<unsigned long long>(d.run), static_cast<unsigned long long>(d.forces),
                  static_cast<unsigned long long>(d.rebuild), combination);
    table << line;
    INFO("combination " << combination << ": " << d.particles << " particles at " << d.time
                        << " s, " << d.rebuilds << " rebuilds, " << d.particle_contacts
                        << " particle and " << d.wall_contacts
                        << " wall contacts in every 100th step, " << d.inserted << " inserted, "
                        << d.discharged << " discharged");
    // the bed really exercises the stages: contacts of both kinds, rebuilds,
    // particles that came and went between them
    CHECK(d.particle_contacts > 150);
    CHECK(d.wall_contacts > 80);
    CHECK(d.rebuilds > 5);
    CHECK(d.inserted > 150);
    CHECK(d.discharged > 0);
    if (kRecordedBuild) {
      const Recorded& r = kRecorded[combination];
      CHECK(d.run == r.run);
      CHECK(d.forces == r.forces);
      CHECK(d.rebuild == r.rebuild);
      all_recorded =
          all_recorded && d.run == r.run && d.forces == r.forces && d.rebuild == r.rebuild;
    }
  }
  if (!kRecordedBuild)
    WARN("not the recorded build: its digests are\n" << table.str());
  else if (!all_recorded)
    WARN("this build's digests:\n" << table.str());
}

TEST_CASE("the gather with and without a branch on the reach gives the same forces bit for bit",
          "[forces]") {
  for (int combination = 0; combination < kStudyEffectCombinations; ++combination) {
    const Scene scene = stirred_bed(combination);
    Simulation sim(scene, 1);
    for (int k = 0; k < 1500; ++k) sim.step();
    // the two gathers on the same state; within_fraction (the last stage's
    // share of entries within reach) picks which one runs
    State with_branch = sim.state(), without_branch = sim.state();
    ForceWorkspace ws_branch, ws_free;
    ws_branch.within_fraction = 0.0;
    ws_free.within_fraction = 0.5;
    REQUIRE(select_force_kernel(scene.effects)(scene, with_branch, ws_branch, 2, {}));
    REQUIRE(select_force_kernel(scene.effects)(scene, without_branch, ws_free, 2, {}));
    INFO("combination " << combination);
    const std::size_t entries = with_branch.pairs.partner.size();
    REQUIRE(entries > 50);
    // the stage measured its share within reach: some in, some out
    CHECK(ws_branch.within_fraction > 0.0);
    CHECK(ws_branch.within_fraction < 1.0);
    CHECK(ws_branch.within_fraction == ws_free.within_fraction);
    const auto same = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
      return a.size() == b.size() &&
             (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
    };
    CHECK(same(with_branch.particles.force, without_branch.particles.force));
    CHECK(same(with_branch.particles.torque, without_branch.particles.torque));
    CHECK(same(with_branch.pairs.history, without_branch.pairs.history));
    CHECK(same(with_branch.body_force, without_branch.body_force));
  }
}
