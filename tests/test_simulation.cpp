// Whole-step physics against closed forms: static overlap, sliding and
// rolling deceleration, cohesion balance, energy conservation, and
// reproducibility.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/error.h"
#include "dem/diagnostics.h"
#include "dem/forces.h"
#include "dem/simulation.h"
#include "dem/thread_ranges.h"
#include "support.h"

using namespace screwdem;
using test::TestEffects;

namespace {

constexpr double kR = 0.002, kG = 9.81;
const double kMass = 2500 * 4.0 / 3.0 * M_PI * kR * kR * kR;
const double kEstar = 1e8 / (2 * (1 - 0.09));

// a floor plane z = 0 and a domain around it
const std::string kFloor =
    "[domain]\nmin = [-0.5, -0.5, -0.01]\nmax = [0.5, 0.5, 0.05]\n"
    "[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n";

double static_overlap() {
  return test::hertz_static_overlap(kMass * kG, kEstar, kR);
}

}  // namespace

TEST_CASE("a sphere resting on a plane has the Hertz static overlap", "[simulation]") {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(fx, kFloor);
  Simulation sim(scene, 1);
  sim.add_particle(0, Vec3(0, 0, kR), Vec3::Zero());
  sim.refresh();
  sim.run_until(0.05);
  const double overlap = kR - sim.state().particles.position[0].z();
  CHECK(overlap == Approx(static_overlap()).epsilon(0.01));
  CHECK(sim.state().particles.velocity[0].norm() < 1e-4);
}

TEST_CASE("a sphere thrown sliding decelerates at mu g until it rolls at 2 v0 / (7 mu g)",
          "[simulation]") {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const double mu = 0.3, v0 = 1.0;
  const Scene scene = test::make_scene(fx, kFloor);
  Simulation sim(scene, 1);
  sim.add_particle(0, Vec3(-0.2, 0, kR - static_overlap()), Vec3(v0, 0, 0));
  sim.refresh();
  const auto slip = [&]() {
    const auto& p = sim.state().particles;
    // contact point velocity: v + w x (-R z)
    return (p.velocity[0] + p.angular_velocity[0].cross(Vec3(0, 0, -kR))).x();
  };
  const double t_roll = 2 * v0 / (7 * mu * kG);
  // deceleration over the middle of the sliding phase
  sim.run_until(0.2 * t_roll);
  const double v1 = sim.state().particles.velocity[0].x(), t1 = sim.state().time;
  sim.run_until(0.6 * t_roll);
  const double v2 = sim.state().particles.velocity[0].x(), t2 = sim.state().time;
  CHECK((v1 - v2) / (t2 - t1) == Approx(mu * kG).epsilon(0.02));
  // the slip velocity falls linearly to zero: find the crossing
  double prev = slip(), prev_t = sim.state().time, t_stick = -1;
  while (t_stick < 0 && sim.state().time < 2 * t_roll) {
    sim.step();
    const double s = slip(), t = sim.state().time;
    if (s <= 1e-3 * v0) t_stick = prev_t + (t - prev_t) * (prev - 1e-3 * v0) / (prev - s);
    prev = s;
    prev_t = t;
  }
  CHECK(t_stick == Approx(t_roll).epsilon(0.02));
  // then it rolls at 5/7 v0
  sim.run_until(1.5 * t_roll);
  CHECK(sim.state().particles.velocity[0].x() == Approx(5.0 / 7.0 * v0).epsilon(0.02));
}

TEST_CASE("rolling friction stops a rolling sphere at the predicted distance, reversing by no more than the spring's recoil",
          "[simulation]") {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = true;
  const double mu_r = 0.05, v0 = 0.1;
  const Scene scene = test::make_scene(fx, kFloor + "[contact]\nrolling_friction = 0.05\n");
  Simulation sim(scene, 1);
  const double z = kR - static_overlap();
  sim.add_particle(0, Vec3(0, 0, z), Vec3(v0, 0, 0), Vec3(0, v0 / z, 0));
  sim.refresh();
  // torque mu_r R |f_n| with rolling: a = 5/7 mu_r g, distance v0^2 / (2 a)
  const double decel = 5.0 / 7.0 * mu_r * kG;
  const double expected = v0 * v0 / (2 * decel);
  const double t_stop = v0 / decel;
  double min_w = 1e9;
  while (sim.state().time < 1.5 * t_stop) {
    sim.step();
    min_w = std::min(min_w, sim.state().particles.angular_velocity[0].y());
  }
  const auto& p = sim.state().particles;
  CHECK(p.position[0].x() == Approx(expected).epsilon(0.02));
  // the tangential spring gives back its small elastic store when the sphere
  // stops; that recoil is tiny next to the initial spin
  CHECK(min_w > -1e-4 * v0 / kR);
  CHECK(std::abs(p.velocity[0].x()) < 1e-3 * v0);
}

TEST_CASE("a sphere sliding on a turning disc loads it with the torque mu m g r",
          "[simulation]") {
  // the floor turns about z at 60 rpm under a sphere at rest 20 mm from the
  // axis: the sphere slides (its contact point catches up with the disc's
  // 0.13 m/s after about 12 ms, at (1 + 5/2) mu g), pulled along at mu m g;
  // the disc feels the opposite force at the contact, a torque -mu m g r
  // about its axis, and the weight m g down (what a drive torque measures)
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const double mu = 0.3, r = 0.02;
  const Scene scene = test::make_scene(
      fx, kFloor + "[walls.motion]\ntype = \"rotation\"\naxis = [0, 0, 1]\nrpm = 60\n"
                  "[run]\nduration = 1\n");  // walls move in the run phase
  Simulation sim(scene, 1);
  sim.add_particle(0, Vec3(r, 0, kR - static_overlap()), Vec3::Zero());
  sim.refresh();
  sim.run_until(0.003);
  const Vec3 torque = sim.state().body_torque[0], force = sim.state().body_force[0];
  INFO("disc torque " << torque.transpose() << " N m, force " << force.transpose() << " N");
  CHECK(torque.z() == Approx(-mu * kMass * kG * r).epsilon(0.01));
  CHECK(force.z() == Approx(-kMass * kG).epsilon(0.01));
  // the pull is along the disc's motion there (+y at (r, 0)): -mu m g on the disc
  CHECK(force.y() == Approx(-mu * kMass * kG).epsilon(0.01));
}

TEST_CASE("rolling friction brings a spinning sphere to rest and never reverses it",
          "[simulation]") {
  // no tangential friction: only the rolling torque acts on the spin
  TestEffects fx;
  fx.gravity = fx.damping = fx.rolling = true;
  const double mu_r = 0.05, w0 = 20.0;
  const Scene scene = test::make_scene(fx, kFloor + "[contact]\nrolling_friction = 0.05\n");
  Simulation sim(scene, 1);
  sim.add_particle(0, Vec3(0, 0, kR - static_overlap()), Vec3::Zero(), Vec3(0, w0, 0));
  sim.refresh();
  // I dw/dt = -mu_r R m g: w falls linearly to zero at t = w0 I / (mu_r R m g)
  const double t_stop = w0 * 0.4 * kR / (mu_r * kG);
  sim.run_until(0.5 * t_stop);
  CHECK(sim.state().particles.angular_velocity[0].y() == Approx(0.5 * w0).epsilon(0.01));
  double min_w = 1e9;
  while (sim.state().time < 2 * t_stop) {
    sim.step();
    min_w = std::min(min_w, sim.state().particles.angular_velocity[0].y());
  }
  CHECK(min_w >= 0.0);
  CHECK(sim.state().particles.angular_velocity[0].norm() == 0.0);
}

TEST_CASE("cohesion holds a particle under a ceiling for k > 1 and lets it fall for k < 1",
          "[simulation]") {
  const std::string ceiling =
      "[domain]\nmin = [-0.05, -0.05, -0.2]\nmax = [0.05, 0.05, 0.01]\n"
      "[[walls]]\nname = \"ceiling\"\nmaterial = \"glass\"\nshape = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, -1]\n";
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.cohesion = true;
  // k = 1 +- 5 %: each side of the balance k |m g| = |m g|, close to it
  for (double k : {1.05, 0.95}) {
    const Scene scene = test::make_scene(fx, ceiling + "[contact]\ncohesion = " + std::to_string(k) + "\n");
    Simulation sim(scene, 1);
    sim.add_particle(0, Vec3(0, 0, -kR), Vec3::Zero());  // touching, no overlap
    sim.refresh();
    const double t_end = 0.15;
    sim.run_until(t_end);
    const double z = sim.state().particles.position[0].z();
    INFO("k = " << k << ": centre at " << z << " m");
    if (k > 1) {
      // held, pressed into the ceiling by (k - 1) m g: the Hertz overlap of
      // that load, (3 (k - 1) m g / (4 E* sqrt(R)))^(2/3), i.e. the floor's
      // static overlap times (k - 1)^(2/3) (a force off by 10 % moves it 7 %)
      const double overlap = static_overlap() * std::pow(k - 1, 2.0 / 3.0);
      CHECK(z + kR == Approx(overlap).epsilon(0.02));
      CHECK(std::abs(sim.state().particles.velocity[0].z()) < 1e-6);
    } else {
      // falls: at (1 - k) g across the cohesion range (1 % of d_p), then
      // freely at g; without the range's slow start it would be 18 % lower
      const double range = 0.01 * 2 * kR, a1 = (1 - k) * kG;
      const double t1 = std::sqrt(2 * range / a1), v1 = a1 * t1, t2 = t_end - t1;
      const double drop = range + v1 * t2 + 0.5 * kG * t2 * t2;
      CHECK(-kR - z == Approx(drop).epsilon(0.001));
    }
  }
}

TEST_CASE("1000 particles in a closed box without damping or friction conserve energy",
          "[simulation][slow]") {
  TestEffects fx;
  fx.gravity = true;
  const Scene scene = test::make_scene(
      fx,
      "[[walls]]\nname = \"box\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
      "max = [0.05, 0.05, 0.08]\nopen_top = false\n"
      "[[fill]]\ntype = \"p\"\nregion = { min = [0.002, 0.002, 0.002], max = [0.048, 0.048, 0.078] }\n"
      "count = 1000\nvelocity = [0.3, -0.2, 0.0]\n");
  Simulation sim(scene, 2);
  REQUIRE(sim.state().particles.size() == 1000);
  // the potential energy counts from the box's floor (z = 0): e0 is the
  // energy the particles can exchange, kinetic and the height they can fall
  const double e0 = contact_census(scene, sim.state()).energies.total();
  double worst = 0;
  for (int chunk = 0; chunk < 100; ++chunk) {
    for (int k = 0; k < 1000; ++k) sim.step();
    const double e = contact_census(scene, sim.state()).energies.total();
    worst = std::max(worst, std::abs(e - e0) / e0);
  }
  INFO("largest relative energy change " << worst);
  CHECK(worst < 1e-3);
  CHECK(sim.state().ledger.lost == 0);
}

namespace {

// a box bin of side `width` and `height` m filled (2 mm from its walls) with
// `count` moving particles, every effect on, cohesion 5 |mg|: a bed that
// keeps many contacts changing, for the threading tests
Scene cohesive_filled_bin(double width, double height, int count) {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = fx.cohesion = true;
  std::ostringstream t;
  t << "[contact]\ncohesion = 5\n"
    << "[[walls]]\nname = \"bin\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
    << "max = [" << width << ", " << width << ", " << height << "]\n"
    << "[[fill]]\ntype = \"p\"\nregion = { min = [0.002, 0.002, 0.002], max = [" << width - 0.002
    << ", " << width - 0.002 << ", " << height - 0.002 << "] }\n"
    << "count = " << count << "\nvelocity = [0.3, -0.2, 0.1]\n";
  return test::make_scene(fx, t.str());
}

}  // namespace

TEST_CASE("two runs with the same thread count are bitwise equal", "[simulation]") {
  // enough particles that a step really uses two threads (kParticlesPerThread)
  const Scene scene = cohesive_filled_bin(0.09, 0.09, 4500);
  auto run = [&]() {
    Simulation sim(scene, 2);
    REQUIRE(sim.active_threads() == 2);
    for (int k = 0; k < 2000; ++k) sim.step();
    CHECK(contact_census(scene, sim.state()).particle_contacts > 200);
    return sim.state().particles;
  };
  const Particles a = run(), b = run();
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.position.data(), b.position.data(), a.size() * sizeof(Vec3)) == 0);
  CHECK(std::memcmp(a.velocity.data(), b.velocity.data(), a.size() * sizeof(Vec3)) == 0);
  CHECK(std::memcmp(a.angular_velocity.data(), b.angular_velocity.data(), a.size() * sizeof(Vec3)) == 0);
}

TEST_CASE("the force stage gives the same forces on 1 to 3 threads with its spills included",
          "[simulation]") {
  // each thread owns a range of particles and spills forces on partners past
  // it; a lost or doubled spill would change some particle's force by a whole
  // contact, far above the rounding of a sum in another order
  const Scene scene = cohesive_filled_bin(0.06, 0.09, 2400);
  Simulation sim(scene, 1);
  for (int k = 0; k < 5000; ++k) sim.step();
  REQUIRE(contact_census(scene, sim.state()).particle_contacts > 1500);
  const ForceKernel forces = select_force_kernel(scene.effects);
  auto forces_on = [&](int threads) {
    State state = sim.state();
    ForceWorkspace ws;
    // what each thread's end call sees: its particles' forces must be
    // complete by then (the second half kick uses them there). The call
    // then scrambles their velocities, as a wild kick would: a thread that
    // still read one of them as a partner would get another force and history
    const std::size_t n = state.particles.size();
    std::vector<Vec3> seen_force(n, Vec3::Constant(std::nan(""))), seen_torque = seen_force;
    std::vector<int> ended(n, 0);
    REQUIRE(forces(scene, state, ws, threads, [&](std::size_t lo, std::size_t hi) {
      for (std::size_t i = lo; i < hi; ++i) {
        seen_force[i] = state.particles.force[i];
        seen_torque[i] = state.particles.torque[i];
        ++ended[i];
        state.particles.velocity[i] += Vec3(30.0, -20.0, 10.0);
        state.particles.angular_velocity[i] += Vec3(-900.0, 500.0, 700.0);
      }
      return true;
    }));
    for (std::size_t i = 0; i < n; ++i) {
      INFO("particle slot " << i << " of " << n << ", " << threads << " threads");
      REQUIRE(ended[i] == 1);
      REQUIRE(seen_force[i] == state.particles.force[i]);
      REQUIRE(seen_torque[i] == state.particles.torque[i]);
    }
    if (threads > 1) {
      // the spills really were used: some partner lies past a range's end
      bool spilled = false;
      for (int t = 0; t + 1 < threads; ++t) spilled = spilled || ws.spill_end[t] > ws.ranges.hi(t);
      CHECK(spilled);
    }
    return state;
  };
  const State one = forces_on(1);
  double largest = 0;
  for (const Vec3& f : one.particles.force) largest = std::max(largest, f.norm());
  REQUIRE(largest > 0);
  for (int threads : {2, 3}) {
    const State many = forces_on(threads);
    double worst_force = 0, worst_torque = 0;
    for (std::size_t i = 0; i < one.particles.size(); ++i) {
      worst_force = std::max(worst_force, (many.particles.force[i] - one.particles.force[i]).norm());
      worst_torque = std::max(worst_torque, (many.particles.torque[i] - one.particles.torque[i]).norm());
    }
    INFO(threads << " threads: largest force difference " << worst_force << " N of " << largest << " N");
    CHECK(worst_force < 1e-12 * largest);
    CHECK(worst_torque < 1e-12 * largest * 0.002);
    CHECK((many.body_force[0] - one.body_force[0]).norm() < 1e-12 * one.body_force[0].norm() + 1e-15);
    CHECK(many.pairs.history == one.pairs.history);
  }
}

TEST_CASE("measured shares follow the threads' speeds, smoothed and bounded", "[simulation]") {
  const std::vector<double> even{0.5, 0.5};
  // equal speeds keep the shares
  const std::vector<double> same = shares_from_speeds(even, {100, 100}, {1.0, 1.0});
  CHECK(same[0] == Approx(0.5));
  // thread 0 took twice as long for the same work: it runs at half the speed,
  // so it should get a third; half of the way there from a half
  const std::vector<double> slow0 = shares_from_speeds(even, {100, 100}, {2.0, 1.0});
  CHECK(slow0[0] == Approx(0.5 * 0.5 + 0.5 / 3.0));
  CHECK(slow0[0] + slow0[1] == Approx(1.0));
  // repeated, the shares converge to the speeds' ratio
  std::vector<double> s = even;
  for (int k = 0; k < 40; ++k) {
    const std::vector<double> work{1000 * s[0], 1000 * s[1]};
    s = shares_from_speeds(s, work, {work[0] / 1.0, work[1] / 3.0});  // speeds 1 and 3
  }
  CHECK(s[0] == Approx(0.25).margin(1e-6));
  // no time or no work measured: the old shares; a stalled thread keeps a tenth of its share
  CHECK(shares_from_speeds(slow0, {100, 100}, {0.0, 1.0}) == slow0);
  CHECK(shares_from_speeds(slow0, {0, 100}, {1.0, 1.0}) == slow0);
  const std::vector<double> stalled = shares_from_speeds({0.05, 0.95}, {5, 95}, {1e6, 1.0});
  CHECK(stalled[0] == Approx(0.05).epsilon(0.05));  // the floor, before the shares are normalised
}

TEST_CASE("measured balance moves work off a slow thread and keeps the forces", "[simulation]") {
  const Scene scene = cohesive_filled_bin(0.06, 0.09, 2400);
  Simulation sim(scene, 1);
  for (int k = 0; k < 2000; ++k) sim.step();
  REQUIRE(contact_census(scene, sim.state()).particle_contacts > 1000);
  const ForceKernel forces = select_force_kernel(scene.effects);
  State one = sim.state();
  ForceWorkspace ws1;
  REQUIRE(forces(scene, one, ws1, 1, {}));

  Scene measured = scene;
  measured.thread_balance = Scene::ThreadBalance::measured;
  State state = sim.state();
  ForceWorkspace ws;
  REQUIRE(forces(measured, state, ws, 2, {}));
  REQUIRE(ws.share.size() == 2);
  CHECK(ws.share[0] == Approx(0.5));
  const std::size_t even_split = ws.ranges.hi(0);
  // as if thread 0 had run at a third of thread 1's speed since the ranges
  // were set; the next lists (a rebuild) take the shares from it
  REQUIRE(ws.stage_time.size() == 2);
  ws.stage_time[0].seconds = 3.0 * ws.range_work[0];
  ws.stage_time[1].seconds = 1.0 * ws.range_work[1];
  // (the same state again, its histories not yet advanced by the first call)
  State again = sim.state();
  again.rebuilds = state.rebuilds + 1;
  REQUIRE(forces(measured, again, ws, 2, {}));
  CHECK(ws.share[0] == Approx(0.5 * 0.5 + 0.5 * 0.25));
  CHECK(ws.ranges.hi(0) < even_split);
  // the particles of the moved split still get every contact once
  double largest = 0, worst = 0;
  for (std::size_t i = 0; i < one.particles.size(); ++i) {
    largest = std::max(largest, one.particles.force[i].norm());
    worst = std::max(worst, (again.particles.force[i] - one.particles.force[i]).norm());
  }
  INFO("largest force difference " << worst << " N of " << largest << " N");
  CHECK(worst < 1e-12 * largest);
  CHECK(again.pairs.history == one.pairs.history);
}

TEST_CASE("a bin that empties through its outlet keeps stepping and later particles fall as usual",
          "[simulation]") {
  // every particle falls through the open floor into the outlet: the step
  // after the last one leaves must neither throw nor lose the ledger
  const std::string open_box =
      "[domain]\nmin = [-0.02, -0.02, -0.1]\nmax = [0.02, 0.02, 0.03]\n"
      "[[fill]]\ntype = \"p\"\nregion = { min = [-0.01, -0.01, 0.0], max = [0.01, 0.01, 0.02] }\n"
      "count = 40\n"
      "[[outlets]]\nregion = { min = [-0.02, -0.02, -0.1], max = [0.02, 0.02, -0.05] }\n";
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.cohesion = true;
  const Scene scene = test::make_scene(fx, open_box + "[run]\nduration = 0.3\n");
  Simulation sim(scene, 2);
  sim.run_until(0.2);  // 0.05 m below the fill takes 0.1 s or less
  CHECK(sim.state().particles.size() == 0);
  CHECK(sim.state().ledger.discharged == 40);
  sim.run_until(0.25);  // the steps after the bin emptied
  CHECK(sim.state().ledger.inserted == 40);
  // particles added to the empty bed are listed and fall as usual
  sim.add_particle(0, Vec3(0, 0, 0.01), Vec3::Zero());
  sim.add_particle(0, Vec3(0.003999, 0, 0.01), Vec3::Zero());
  sim.refresh();
  sim.run_until(0.3);
  REQUIRE(sim.state().particles.size() == 2);
  CHECK(sim.state().particles.position[0].z() < 0.01 - 0.5 * 9.81 * 0.04 * 0.04);
}

TEST_CASE("a pour into a closed box that cannot hold its count stops at max_time with the count",
          "[simulation]") {
  // a closed 2 cm box holds a few hundred 4 mm particles, the pour asks for
  // 2000 (which the domain could hold): the fill must end, not pour forever
  const std::string closed_box =
      "[domain]\nmin = [-0.05, -0.05, -0.05]\nmax = [0.05, 0.05, 0.05]\n"
      "[[walls]]\nname = \"box\"\nmaterial = \"glass\"\nshape = \"box\"\n"
      "min = [-0.01, -0.01, -0.01]\nmax = [0.01, 0.01, 0.01]\n"
      "[[fill]]\nname = \"bin\"\ntype = \"p\"\nmethod = \"pour\"\nrate = 20000\nmax_time = 0.05\n"
      "region = { min = [-0.008, -0.008, -0.008], max = [0.008, 0.008, 0.008] }\ncount = 2000\n"
      "[run]\nduration = 1.0\n";
  TestEffects fx;
  fx.gravity = fx.damping = true;
  const Scene scene = test::make_scene(fx, closed_box);
  Simulation sim(scene, 1);
  std::string message;
  try {
    while (!sim.done() && sim.state().time < 1.0) sim.step();
  } catch (const Error& e) {
    message = e.what();
  }
  CHECK_THAT(message, Catch::Matchers::Contains("fill 'bin': placed "));
  CHECK_THAT(message, Catch::Matchers::Contains(" of 2000 particles by max_time = 0.05 s"));
  CHECK(sim.state().time == Approx(0.05).margin(2 * scene.dt));
  CHECK(sim.state().particles.size() > 20);
  CHECK(sim.state().particles.size() < 2000);
}
