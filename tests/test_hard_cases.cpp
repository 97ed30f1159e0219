// Hard cases stay stable: fast impacts on the thin blade rim, a sphere sliding
// over the blade's sharp tip edge, a particle created deep in a wall, a
// cohesive bed at rest, a sphere held in the corner of a turning screw,
// rolling on a curved helicoid, the stable time-step limit, and non-finite
// values. Each test says what it would catch (docs/physics.md, "Hard cases").
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io/design_file.h"
#include "dem/diagnostics.h"
#include "dem/simulation.h"
#include "dem/time_step.h"
#include "io/checkpoint.h"
#include "io/hdf5_file.h"
#include "app/run_job.h"
#include "screws/blade_profile.h"
#include "screws/design.h"
#include "support.h"

using namespace screwdem;
using Catch::Matchers::Contains;
using test::TestEffects;

namespace {

constexpr double kR = 0.002, kG = 9.81;  // m, m/s^2: the study's particle
const double kMass = 2500 * 4.0 / 3.0 * M_PI * kR * kR * kR;
const double kEstar = 1e8 / (2 * (1 - 0.3 * 0.3));

// ---- a short screw A (1.5 turns, 72 mm) as a scene builds it ----

const char* kShortA =
    "name = \"A-short\"\nstart = -0.036\nlength = 0.072\n"
    "[blade]\nstart = -0.035\nturns = 1.5\n[[blade.pitches]]\nradius = 0.019\n";

// the design file (the same text at each call); level sets go to the tests' cache
std::string short_design_file() {
  const std::string dir = std::string(SCREWDEM_BINARY_DIR) + "/test-hard-cases";
  std::filesystem::create_directories(dir);
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  const std::string file = dir + "/A-short.toml";
  std::ofstream(file) << kShortA;
  return file;
}

// the screw wall (blade level set + exact shaft) turning at `rpm` about +x, in
// a box domain; with `casing` the study's 40 mm tube round it
std::string screw_scene(double rpm, bool casing) {
  // without a casing, room for a particle thrown off the rim
  const std::string w = casing ? "0.03" : "0.06";
  std::string s =
      "[domain]\nmin = [-0.05, -" + w + ", -" + w + "]\nmax = [0.05, " + w + ", " + w + "]\n" +
      "[[walls]]\nname = \"screw\"\nmaterial = \"glass\"\nshape = \"screw\"\ndesign = \"" +
      short_design_file() +
      "\"\nvoxel_size = 2e-4\n"
      "[walls.motion]\ntype = \"rotation\"\naxis = [1, 0, 0]\nrpm = " +
      std::to_string(rpm) + "\n";
  if (casing)
    s += "[[walls]]\nname = \"casing\"\nmaterial = \"glass\"\nshape = \"cylinder\"\n"
         "start = [-0.04, 0, 0]\nend = [0.04, 0, 0]\nradius = 0.020\n";
  return s + "[run]\nduration = 100\n";
}

// body frame of the screw (body 0) at the state's pose: axial s, radius, angle
struct Cyl {
  double s, r, theta;
};
Cyl body_cyl(const Scene& scene, const State& st, const Vec3& x) {
  const Vec3 b = st.poses[0].rotation.transpose() * (x - scene.bodies[0].motion.axis_origin);
  return {b.x(), std::hypot(b.y(), b.z()), std::atan2(b.z(), b.y())};
}

// world position of body-frame (r, theta, s) at the state's pose
Vec3 world_of(const Scene& scene, const State& st, const ScrewDesign& d, double r, double theta,
              double s) {
  return scene.bodies[0].motion.axis_origin + st.poses[0].rotation * d.point(r, theta, s);
}

double wrap_pi(double a) { return std::remainder(a, 2 * M_PI); }

// The deepest overlap of a sphere meeting a flat wall head-on under Hertz
// with the normal damping law of paper-model.md (c_n = 0.3, the default),
// as a share of the undamped Hertz overlap (time_step.h, hertz_max_overlap):
// delta'' = -4/3 delta^(3/2) - c_n sqrt(6 sqrt(delta)) delta' in units
// m* = E* = R* = 1 at speed 1 (test::unit_impact), where the undamped
// overlap is (15/16)^(2/5). With no other parameter in those units, the
// share depends on c_n alone (0.7375 at 0.3).
double damped_overlap_share(double c_n) {
  const test::UnitImpact impact = test::unit_impact([c_n](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -4.0 / 3.0 * xp * std::sqrt(xp) - c_n * std::sqrt(6 * std::sqrt(xp)) * v;
  });
  return impact.deepest / std::pow(15.0 / 16.0, 0.4);
}
const double kDampedShare = damped_overlap_share(0.3);

// overlap (m; -R beyond reach) of a particle at x with part `part` (0 blade,
// 1 shaft) of the screw: the scene's own wall query, as the force kernel sees it
double part_overlap(const Scene& scene, const State& st, int part, const Vec3& x) {
  const Body& b = scene.bodies[0];
  WallSample w;
  if (!query_wall(b, st.poses[0], *b.parts[part], x, 2 * kR, w)) return -kR;
  return kR - w.distance;
}

}  // namespace

// (a) What it catches: a contact missed or lost at speed (the wall list or the
// swept reach of a turning part not refreshed, a too-thin level-set band, a
// sign error inside the 2 mm blade) lets the sphere tunnel: its centre then
// crosses the blade's mid-surface inside the tip radius. With the casing's
// 1 mm tip clearance it cannot cross at all; without it, a sphere that hits
// the rim edge itself may be deflected over the rim, beyond the tip radius.
TEST_CASE("a 5 m/s particle hitting the blade rim of a screw at 900 rpm never passes through",
          "[hard]") {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = true;
  const Scene cased = test::make_scene(fx, screw_scene(-900, true));
  const Scene open = test::make_scene(fx, screw_scene(-900, false));
  const ScrewDesign d = read_design_file(short_design_file());
  const BladeProfile blade = blade_profiles(d).front();
  const double tip = 0.019;
  INFO("dt " << cased.dt << " s (" << cased.dt / cased.rayleigh_time << " t_R)");
  int over_the_rim = 0;
  const auto shoot = [&](const Scene& scene, double side, double r, double phi, double slant) {
    Simulation sim(scene, 1);
    const State& st = sim.state();
    const double theta0 = blade.body_angle(phi), mid0 = blade.axial(phi);
    // start 1 mm (axially) clear of the face, moving at 5 m/s toward it
    const double s0 = mid0 + side * (0.5 * d.blade_thickness + kR / 0.9 + 1e-3);
    const Vec3 x0 = world_of(scene, st, d, r, theta0, s0);
    const Vec3 tangential = Vec3::UnitX().cross(x0).normalized();
    const Vec3 v0 = 5.0 * (-side * Vec3::UnitX() + slant * tangential).normalized();
    sim.add_particle(0, x0, v0);
    sim.refresh();
    double theta_prev = theta0, unwrapped = theta0, deepest = 0, now = side;
    for (int k = 0; k < 400; ++k) {
      sim.step();
      REQUIRE(st.particles.size() == 1);
      const Vec3& x = st.particles.position[0];
      const Cyl c = body_cyl(scene, st, x);
      unwrapped += wrap_pi(c.theta - theta_prev);
      theta_prev = c.theta;
      // the same flight's mid-surface at the particle's angle
      const double offset = c.s - blade.axial(phi + d.hand() * (unwrapped - theta0));
      deepest = std::max(deepest, part_overlap(scene, st, 0, x));
      INFO("side " << side << ", r " << r * 1e3 << " mm, phi " << phi << ", slant " << slant
                   << ", step " << st.step << ": axial offset from the mid-surface " << offset * 1e3
                   << " mm at r = " << c.r * 1e3 << " mm");
      // a change of side only over the rim, never through the blade
      if (offset * now < 0) {
        REQUIRE(c.r > tip);
        now = -now;
        ++over_the_rim;
      }
    }
    INFO("deepest blade overlap " << deepest * 1e3 << " mm");
    // it did hit the blade (about 0.2 mm at 5 m/s, less on the slant)
    CHECK(deepest > 0.02e-3);
    CHECK(deepest < 0.5e-3);
    if (&scene == &cased) {
      // and bounced back off the face it was shot at (the casing keeps it off the rim)
      CHECK(side * st.particles.velocity[0].x() > 0);
      if (slant == 0) {
        // straight shots: the damped Hertz overlap of the normal approach.
        // The face's normal n makes the helix angle with the axis, n_x = r /
        // sqrt(r^2 + (p / 2 pi)^2); turning at w the face moves along the
        // axis at -hand (p / 2 pi) w, so the approach is n_x (5 m/s + side
        // times that). With the damping the deepest overlap is
        // kDampedShare of the undamped one, at any speed (a 1D integration
        // of the damped Hertz law, below). Measured: 0.93 to 0.99 of it (the
        // 0.2 mm voxels of the level set, against a 0.15 mm overlap); a
        // stiffness off by a factor 2 would move it by 30 %, no damping by 35 %.
        const double rate = blade.axial_rate(phi), omega = -900 * 2 * M_PI / 60;
        const double n_x = r / std::hypot(r, rate);
        const double approach = n_x * (5.0 + side * -d.hand() * rate * omega);
        const double expected = kDampedShare * hertz_max_overlap(kEstar, kR, kMass, approach);
        INFO("normal approach " << approach << " m/s: damped Hertz overlap " << expected * 1e3
                                << " mm");
        CHECK(deepest == Approx(expected).epsilon(0.1));
      }
    }
  };
  // into both faces, 2 mm and 1 mm inside the rim (the casing allows 18 mm at
  // most), at several places along the turn, straight and slanted
  for (double side : {-1.0, 1.0})
    for (double phi : {2.0, 4.0, 6.5}) {
      for (double r : {0.017, 0.018})
        for (double slant : {0.0, 0.5}) shoot(cased, side, r, phi, slant);
      // no casing: onto the rim edge itself, centres 0.5 to 1.5 mm beyond it
      for (double r : {0.0195, 0.020, 0.0205}) shoot(open, side, r, phi, 0.0);
    }
  INFO(over_the_rim << " times a shot went over the rim");
}

// (b) What it catches: a level set whose value or gradient jumps near the
// blade's convex tip edge (a band or sign glitch, a wrong interpolation
// stencil, the closest point switching between face and rim) gives a force
// step; the exact field is C1 across the edge (the distance to the face, then
// to the edge circle), so the force must fall smoothly from its plateau to 0.
TEST_CASE("the wall force on a sphere sliding over the blade's sharp tip edge is continuous",
          "[hard]") {
  TestEffects fx;
  fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(fx, screw_scene(0, false));
  const ScrewDesign d = read_design_file(short_design_file());
  const BladeProfile blade = blade_profiles(d).front();
  for (double phi : {2.5, 5.0}) {
    Simulation sim(scene, 1);
    const State& st = sim.state();
    // a centre 30 um into the face, moved radially outward from r = 17 mm
    // past the rim (19 mm) in 2 um steps: on the face, over the edge, off.
    // Up to the rim its axial position keeps the overlap (placed by the
    // scene's own wall query: the helicoid curves), then it stays.
    const double theta = blade.body_angle(phi);
    const double face = blade.axial(phi) + 0.5 * d.blade_thickness;
    const auto axial = [&](double r) {
      double s = face + kR;
      for (int k = 0; k < 30; ++k) {
        const Vec3 x = world_of(scene, st, d, std::min(r, 0.019), theta, s);
        s += part_overlap(scene, st, 0, x) - 30e-6;  // the normal is near the axis: converges
      }
      return s;
    };
    sim.add_particle(0, world_of(scene, st, d, 0.017, theta, axial(0.017)), Vec3::Zero());
    std::vector<Vec3> force;
    for (double r = 0.017; r < 0.0198; r += 2e-6) {
      sim.state().particles.position[0] = world_of(scene, st, d, r, theta, axial(r));
      sim.refresh();
      force.push_back(st.particles.force[0]);
    }
    double peak = 0, jump = 0, magnitude_jump = 0, turn = 0;
    std::size_t at = 0;
    for (std::size_t k = 0; k < force.size(); ++k) {
      peak = std::max(peak, force[k].norm());
      if (k == 0) continue;
      magnitude_jump = std::max(magnitude_jump, std::abs(force[k].norm() - force[k - 1].norm()));
      if (force[k].norm() > 0 && force[k - 1].norm() > 0)
        turn = std::max(
            turn, std::acos(std::min(1.0, force[k].normalized().dot(force[k - 1].normalized()))));
      if ((force[k] - force[k - 1]).norm() > jump) {
        jump = (force[k] - force[k - 1]).norm();
        at = k;
      }
    }
    INFO("phi " << phi << ": peak " << peak << " N (Hertz at 30 um: "
                << 4.0 / 3.0 * kEstar * std::sqrt(kR) * std::pow(30e-6, 1.5)
                << " N), largest step change " << jump << " N at r = " << (17 + 2e-3 * double(at))
                << " mm, of the magnitude " << magnitude_jump << " N, largest turn "
                << turn * 180 / M_PI << " deg; " << force.size() << " samples");
    // on the face at first, out of contact at the end: the path crosses the edge
    CHECK(force.front().norm() > 0.5 * peak);
    CHECK(force.back().norm() == 0.0);
    // the magnitude is continuous (the level set's trilinear value): about
    // 1.1 % of the peak per 2 um step where it falls fastest
    CHECK(magnitude_jump < 0.015 * peak);
    // the direction (the gradient of that interpolant) kinks where the path
    // crosses a voxel face in the curved field round the edge, by up to about
    // voxel / distance to the edge (0.2 / 2 mm, 0.1 rad; measured 4 to 5 deg):
    // the vector may step by 5 % of the peak there, never more than 6 %
    // (docs/physics.md)
    CHECK(turn < 0.12);
    CHECK(jump < 0.06 * peak);
  }
}

// (c) What it catches: a particle created deep in a wall (a tool, a restart)
// without a word, and a push-out faster than its stored Hertz energy allows
// (energy created by the contact law), or through the wall.
TEST_CASE("a particle created overlapping a wall by 0.6 r is pushed out, bounded, with a warning",
          "[hard]") {
  for (bool damping : {false, true}) {
    TestEffects fx;
    fx.damping = fx.friction = damping;
    const Scene scene = test::make_scene(
        fx,
        "[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.01, 0.01, 0.2]\n"
        "[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"plane\"\npoint = [0, 0, 0]\n"
        "normal = [0, 0, 1]\n");
    Simulation sim(scene, 1);
    const double overlap = 0.6 * kR;
    sim.add_particle(0, Vec3(0, 0, kR - overlap), Vec3::Zero());
    sim.refresh();
    // the warning names the particle and the overlap, once
    REQUIRE(sim.warnings().size() == 1);
    CHECK_THAT(sim.warnings()[0], Contains("particle id 0") && Contains("1.2 mm"));
    sim.refresh();
    CHECK(sim.warnings().size() == 1);
    // and at the start of a run from such a state (a restart)
    CHECK(Simulation(scene, sim.state(), 1).warnings().size() == 1);
    // no damping: the exit speed is that of the stored Hertz energy; with
    // damping (c_n = 0.3) less. Nothing caps it (docs/physics.md).
    const double u = 8.0 / 15.0 * kEstar * std::sqrt(kR) * std::pow(overlap, 2.5);
    const double bound = std::sqrt(2 * u / kMass);
    double fastest = 0;
    for (int k = 0; k < 300; ++k) {
      sim.step();
      REQUIRE(sim.state().particles.size() == 1);
      fastest = std::max(fastest, sim.state().particles.velocity[0].norm());
      REQUIRE(sim.state().particles.position[0].z() > kR - overlap);
    }
    const auto& p = sim.state().particles;
    INFO("damping " << damping << ": fastest " << fastest << " m/s, Hertz bound " << bound
                    << " m/s");
    CHECK(fastest <= 1.001 * bound);
    CHECK(fastest > (damping ? 0.2 : 0.95) * bound);  // Verlet keeps 98.8 % at this stiffness
    CHECK(p.position[0].z() > kR);                    // out and away
    CHECK(p.velocity[0].z() > 0);
  }
}

// (d) What it catches: energy pumped into a bed at rest, e.g. by cohesion
// switching on and off at the edge of its range between steps, by the
// tangential springs, or by the wall contacts: the kinetic energy would stop
// falling or jump. At 20 |mg| every contact is held by a force 20 times the
// weight, the hardest case for the contact laws at rest.
TEST_CASE("a cohesive bed at 20 |mg| sits for 1e5 steps with kinetic energy that never grows",
          "[hard]") {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = fx.cohesion = true;
  const Scene scene = test::make_scene(
      fx,
      "[contact]\ncohesion = 20\n"
      "[[walls]]\nname = \"bin\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
      "max = [0.0242, 0.0242, 0.1]\n");
  Simulation sim(scene, 1);
  // a dense bed: 6 x 6 x 6 particles on a lattice, just touching, odd layers
  // shifted by 0.1 mm so that the columns are not exactly aligned
  const double gap = 2 * kR;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) {
        const double shift = (k % 2) * 0.1e-3;
        sim.add_particle(0, Vec3(kR + i * gap + shift, kR + j * gap + shift, kR + k * gap * 0.9999),
                         Vec3::Zero());
      }
  sim.refresh();
  const std::size_t n = sim.state().particles.size();
  REQUIRE(n == 216);
  constexpr int kSteps = 100000, kWindow = 5000;
  std::vector<double> window_max;
  double ke_max = 0;
  for (int k = 1; k <= kSteps; ++k) {
    sim.step();
    if (k % 10 == 0) ke_max = std::max(ke_max, kinetic_energies(scene, sim.state()).kinetic());
    if (k % kWindow == 0) {
      window_max.push_back(ke_max);
      ke_max = 0;
    }
  }
  // J: rounding, 1e-30 J per particle (1e-13 m/s: positions of 1 cm move
  // in steps of 2e-18 m, 2e-13 m/s at this dt); the bed falls to 1e-27 J
  const double floor = 1e-30 * double(n);
  std::ostringstream seen;
  for (double m : window_max) seen << m / double(n) << " ";
  INFO("largest kinetic energy per particle in each window of " << kWindow
                                                                << " steps: " << seen.str() << "J");
  // the largest KE of each window is at most the previous window's (or
  // below the floor): the bed never gains energy from one window to the next
  for (std::size_t w = 1; w < window_max.size(); ++w)
    CHECK((window_max[w] <= window_max[w - 1] || window_max[w] < floor));
  CHECK(window_max.back() < 1e-4 * window_max.front());
  CHECK(sim.state().ledger.lost == 0);
}

// (e) What it catches: the blade level set and the exact shaft fighting in the
// corner (two contacts whose normals and histories disagree, chatter between
// steps, a wall list that drops a part as the body turns): the force would jump
// or grow, and the sphere would leave the corner.
TEST_CASE("a sphere held in the blade-shaft corner of a screw at 900 rpm feels a smooth force",
          "[hard]") {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = fx.cohesion = true;
  const Scene scene = test::make_scene(fx, "[contact]\ncohesion = 20\n" + screw_scene(-900, false));
  const ScrewDesign d = read_design_file(short_design_file());
  const BladeProfile blade = blade_profiles(d).front();
  Simulation sim(scene, 1);
  const State& st = sim.state();
  // in the corner on the +x face, 10 um into the shaft and the blade (placed
  // by the scene's own wall query), moving with the screw
  const double phi = 4.0, r = d.shaft_radius() + kR - 10e-6;
  double s = blade.axial(phi) + 0.5 * d.blade_thickness + kR;
  for (int k = 0; k < 30; ++k)
    s += part_overlap(scene, st, 0, world_of(scene, st, d, r, blade.body_angle(phi), s)) - 10e-6;
  const Vec3 x0 = world_of(scene, st, d, r, blade.body_angle(phi), s);
  REQUIRE(part_overlap(scene, st, 0, x0) == Approx(10e-6).epsilon(1e-3));
  REQUIRE(part_overlap(scene, st, 1, x0) == Approx(10e-6).epsilon(1e-3));
  const Vec3 omega = st.poses[0].angular_velocity;
  REQUIRE(omega.norm() == Approx(900 * 2 * M_PI / 60));
  sim.add_particle(0, x0, omega.cross(x0));
  sim.refresh();
  // held by cohesion (20 |mg|) against the centrifugal 7 g and gravity
  const double fc = 20 * kMass * kG;
  std::vector<Vec3> force;
  double min_blade = 1, min_shaft = 1, max_overlap = 0, slip = 0;
  for (int k = 0; k < 3000; ++k) {  // 33 ms, half a turn
    sim.step();
    REQUIRE(st.particles.size() == 1);
    const Vec3& x = st.particles.position[0];
    if (k < 200) continue;  // 2 ms to settle into the corner
    force.push_back(st.particles.force[0]);
    const double ob = part_overlap(scene, st, 0, x), os = part_overlap(scene, st, 1, x);
    min_blade = std::min(min_blade, ob);
    min_shaft = std::min(min_shaft, os);
    max_overlap = std::max({max_overlap, ob, os});
    slip = std::max(slip, (st.particles.velocity[0] - omega.cross(x)).norm());
  }
  double peak = 0;
  std::vector<double> steps;
  for (std::size_t k = 0; k < force.size(); ++k) {
    peak = std::max(peak, force[k].norm());
    if (k) steps.push_back((force[k] - force[k - 1]).norm());
  }
  std::sort(steps.begin(), steps.end());
  const double jump = steps.back(), p99 = steps[steps.size() * 99 / 100];
  const double centripetal = kMass * omega.squaredNorm() * r;
  INFO("net wall force peak " << peak << " N (m w^2 r = " << centripetal << " N, cohesion " << fc
                              << " N), largest step change " << jump << " N, 99th percentile "
                              << p99 << " N; overlaps blade >= " << min_blade * 1e6
                              << " um, shaft >= " << min_shaft * 1e6 << " um, max "
                              << max_overlap * 1e6 << " um; speed relative to the screw <= " << slip
                              << " m/s");
  // it stays in the corner, touching both, with small overlaps
  CHECK(min_blade > 0);
  CHECK(min_shaft > 0);
  CHECK(max_overlap < 50e-6);
  CHECK(slip < 0.1);  // it rolls to and fro along the corner's helical groove
  // bounded: the net force turns it with the screw and holds it up
  CHECK(peak < 1.5 * (centripetal + kMass * kG));
  // smooth: a step changes the force by under 1 % of each contact's force
  // (F_c) 99 times in 100 (no chatter between the two contacts), and by at
  // most 20 % at the few steps where the sphere, rolling along the corner,
  // crosses a voxel face of the blade's level set, where the field's
  // gradient kinks (measured 13 %; see the tip edge case above)
  CHECK(p99 < 0.01 * fc);
  CHECK(jump < 0.2 * fc);
}

// (f) What it catches: tangential history that creates energy when the contact
// frame turns (a history rotated into the new tangent plane with a wrong
// length or sign, a stale history reused): without damping the sphere rolling
// down the spiral blade would end with more energy than it started with.
TEST_CASE("a sphere rolling down a static helicoid never gains mechanical energy", "[hard]") {
  TestEffects fx;
  fx.gravity = fx.friction = true;  // no damping, no rolling resistance: only sticking springs
  const Scene scene =
      test::make_scene(fx, "[gravity]\nvector = [-9.81, 0, 0]\n" + screw_scene(0, false));
  const ScrewDesign d = read_design_file(short_design_file());
  const BladeProfile blade = blade_profiles(d).front();
  Simulation sim(scene, 1);
  const State& st = sim.state();
  // on the upper (+x) face at r = 12 mm, at the static overlap of its weight
  const double phi = 4.0, r = 0.012;
  const double helix = std::atan(blade.axial_rate(phi) / r);
  const double rest =
      std::pow(3 * kMass * kG * std::cos(helix) / (4 * kEstar * std::sqrt(kR)), 2.0 / 3.0);
  Vec3 x = world_of(scene, st, d, r, blade.body_angle(phi),
                    blade.axial(phi) + 0.5 * d.blade_thickness + kR / std::cos(helix));
  for (int k = 0; k < 20; ++k) {  // onto the level set's surface along its normal
    WallSample w;
    REQUIRE(query_wall(scene.bodies[0], st.poses[0], *scene.bodies[0].parts[0], x, 2 * kR, w));
    x += (kR - rest - w.distance) * w.normal;
  }
  sim.add_particle(0, x, Vec3::Zero());
  sim.refresh();
  const double e0 = contact_census(scene, st).energies.total();
  const Vec3 start = x;
  double worst = -1, fastest = 0, slip = 0;
  for (int k = 0; k < 9000; ++k) {  // 0.1 s
    sim.step();
    REQUIRE(st.particles.size() == 1);
    const auto& p = st.particles;
    const double e = contact_census(scene, st).energies.total();
    worst = std::max(worst, e - e0);
    fastest = std::max(fastest, p.velocity[0].norm());
    WallSample w;
    if (query_wall(scene.bodies[0], st.poses[0], *scene.bodies[0].parts[0], p.position[0], kR, w))
      slip = std::max(slip, (p.velocity[0] + p.angular_velocity[0].cross(-kR * w.normal)).norm());
  }
  const Vec3 end = st.particles.position[0];
  const double drop = start.x() - end.x();
  const Cyl c0 = body_cyl(scene, st, start), c1 = body_cyl(scene, st, end);
  INFO("dropped " << drop * 1e3 << " mm, turned " << wrap_pi(c1.theta - c0.theta)
                  << " rad round the axis, r " << c0.r * 1e3 << " -> " << c1.r * 1e3
                  << " mm; fastest " << fastest << " m/s, slip <= " << slip
                  << " m/s; largest energy gain " << worst << " J of m g h = " << kMass * kG * drop
                  << " J");
  // it rolled (mostly: the spin carries near the rolling share of the
  // energy) a curved path down and out along the blade
  CHECK(drop > 3e-3);
  CHECK(std::abs(wrap_pi(c1.theta - c0.theta)) > 0.2);
  const Energies e = kinetic_energies(scene, st);
  INFO("rotational share of the kinetic energy " << e.rotational / e.kinetic()
                                                 << " (rolling: 2/7 = 0.286)");
  CHECK(e.rotational > 0.2 * e.kinetic());
  // kinetic + gravitational + Hertz never above the start, to a part in 1e4
  // of the work of gravity (the Verlet energy error of the contact)
  CHECK(worst < 1e-4 * kMass * kG * drop);
}

// (g) The scene reader's test ("a time step just below the stable limit runs,
// just above it is refused", test_scene_file.cpp, also tagged [hard]) checks
// the limit; this one runs at 0.499 t_R. What it catches: a limit above the
// step at which the integrator stays accurate: an undamped bounce must give
// back its energy, at impact speeds up to twice the feeder's tip speed.
TEST_CASE("a step just below the stable limit bounces a sphere keeping its energy", "[hard]") {
  TestEffects fx;
  const Scene scene = test::make_scene(
      fx,
      "[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.01, 0.01, 0.01]\n"
      "[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"plane\"\npoint = [0, 0, 0]\n"
      "normal = [0, 0, 1]\n[time_step]\nrayleigh_fraction = 0.499\n");
  REQUIRE(scene.dt < 0.5 * scene.rayleigh_time);
  REQUIRE(scene.dt > 0.49 * scene.rayleigh_time);
  for (double v : {0.1, 0.5, 1.0, 2.0, 4.0}) {
    Simulation sim(scene, 1);
    sim.add_particle(0, Vec3(0, 0, kR + 1e-5), Vec3(0, 0, -v));
    sim.refresh();
    int steps = 0;
    while (sim.state().particles.velocity[0].z() < 0 ||
           sim.state().particles.position[0].z() < kR) {
      sim.step();
      REQUIRE(++steps < 1000);
    }
    const double e = sim.state().particles.velocity[0].norm() / v;
    INFO(v << " m/s: restitution " << e << " after " << steps << " steps");
    // measured: within 2 % of 1
    CHECK(e == Approx(1.0).margin(0.03));
  }
}

// (h) What it catches: a NaN or infinity that runs on silently (a position
// outside every comparison is counted as lost by the sinks, or crashes the
// cell grid), or a message that does not say which particle and which step.
TEST_CASE("a non-finite particle state stops the run, naming the particle and the step", "[hard]") {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(
      fx,
      "[domain]\nmin = [-0.01, -0.01, -0.01]\nmax = [0.03, 0.01, 0.01]\n"
      "[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"plane\"\npoint = [0, 0, 0]\n"
      "normal = [0, 0, 1]\n");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int field = 0; field < 5; ++field) {
    Simulation sim(scene, 1);
    for (int i = 0; i < 3; ++i) sim.add_particle(0, Vec3(0.01 * i, 0, kR), Vec3::Zero());
    sim.refresh();
    for (int k = 0; k < 10; ++k) sim.step();
    auto& p = sim.state().particles;
    const std::size_t i = std::find(p.id.begin(), p.id.end(), std::uint64_t{1}) - p.id.begin();
    if (field == 0) p.position[i].x() = nan;
    if (field == 1) p.velocity[i].z() = inf;
    if (field == 2) p.angular_velocity[i].y() = nan;
    if (field == 3) p.force[i].x() = -inf;
    if (field == 4) p.torque[i].z() = nan;
    INFO("field " << field);
    // the message names the field among those not finite (the step may have
    // spread it: an infinite velocity drifts the position to infinity)
    const char* names[] = {"position", "velocity", "angular velocity", "force", "torque"};
    std::string message;
    try {
      sim.step();
    } catch (const std::exception& e) {
      message = e.what();
    }
    CHECK_THAT(message, Contains("particle id 1 ") && Contains("at step 11 "));
    const std::size_t from = message.find("has a non-finite ");
    REQUIRE(from != std::string::npos);
    const std::string listed = message.substr(from, message.find(';', from) - from);
    CHECK_THAT(listed, Contains(names[field]));
  }
  // added from outside: refused at refresh, before the cell grid sees it
  {
    Simulation sim(scene, 1);
    sim.add_particle(0, Vec3(0, 0, kR), Vec3(0, nan, 0));
    CHECK_THROWS_WITH(sim.refresh(), Contains("particle id 0 ") && Contains("at step 0 "));
  }
  // a finite state whose forces are not: two centres that the drift brings
  // onto the same point exactly (the contact normal is 0/0), caught after
  // the second half kick, which each thread runs inside the force stage
  {
    Simulation sim(scene, 1);
    // -dt + dt * 1 is 0 exactly, for both (no force, and g has no x part)
    const double dt = scene.dt;
    sim.add_particle(0, Vec3(-dt, 0, 0.005), Vec3(1, 0, 0));
    sim.add_particle(0, Vec3(dt, 0, 0.005), Vec3(-1, 0, 0));
    sim.refresh();
    auto& p = sim.state().particles;
    for (std::size_t i = 0; i < p.size(); ++i) p.force[i] = p.torque[i] = Vec3::Zero();
    CHECK_THROWS_WITH(sim.step(), Contains("stage 'forces and second half kick' at step 1 ") &&
                                      Contains("particle id "));
  }
}

// (h) through the job: what it had is saved before the error is reported.
// What it catches: a failure that leaves no HDF5 file or no summary, or a
// summary that does not say "failed" with the particle and the step.
TEST_CASE("a job whose state turns non-finite writes its file and a failed summary", "[hard]") {
  namespace fs = std::filesystem;
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(
      fx,
      "[[walls]]\nname = \"bin\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\n"
      "max = [0.03, 0.03, 0.06]\n"
      "[[fill]]\ntype = \"p\"\nregion = { min = [0.002, 0.002, 0.01], max = [0.028, 0.028, 0.05] "
      "}\n"
      "count = 20\n[run]\nduration = 0.01\n"
      "[output]\nsnapshot_interval = 0.001\nseries_interval = 0.0005\n");
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "hard-nan-job";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // a restart whose particle id 7 sits on particle 8's centre: every value
  // finite (a checkpoint with a non-finite one is refused at the read), but
  // their contact's normal is 0 / 0 at the next step; the message names the
  // first of the two in the particles' order, id 8
  Simulation sim(scene, 1);
  for (int k = 0; k < 100; ++k) sim.step();
  State bad = sim.state();
  const auto slot_of = [&](std::uint64_t id) {
    return static_cast<std::size_t>(
        std::find(bad.particles.id.begin(), bad.particles.id.end(), id) - bad.particles.id.begin());
  };
  const std::size_t i = slot_of(7), j = slot_of(8);
  REQUIRE(i < bad.particles.size());
  REQUIRE(j < bad.particles.size());
  bad.particles.position[i] = bad.particles.position[j];
  bad.rebuild_needed = true;
  write_checkpoint((dir / "checkpoint.h5").string(), scene, bad, JobCounters{}, 1, "periodic");

  RunOptions o;
  o.out_dir = dir.string();
  o.progress = false;
  o.plots = false;
  o.resume = true;
  CHECK_THROWS_WITH(run_job(scene, o), Contains("particle id 8 ") && Contains("at step 101 "));
  // the file holds what it had: series rows and snapshots up to the failure
  REQUIRE(fs::exists(dir / "test.h5"));
  h5::Handle f = h5::open_file((dir / "test.h5").string());
  const auto steps = h5::read_doubles(f.id(), "/series/step");
  REQUIRE(!steps.empty());
  CHECK(steps.back() == 101);
  std::ifstream in(dir / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(summary, Contains("\"status\": \"failed\""));
  CHECK_THAT(summary, Contains("particle id 8 ") && Contains("at step 101 "));
}

// (h) Scene values: TOML has nan and inf literals; each is refused where the
// scene is read, with the file, the line and the key.
TEST_CASE("nan and inf in a scene are refused with file, line and key", "[hard]") {
  TestEffects fx;
  struct Bad {
    std::string toml, key;
  };
  const std::vector<Bad> cases = {
      {"[gravity]\nvector = [0, 0, -inf]\n", "gravity.vector"},
      {"[time_step]\nvalue = nan\n", "time_step.value"},
      {"[contact]\ncohesion = +inf\n", "contact.cohesion"},
      {"[run]\nduration = inf\n", "run.duration"},
      {"[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"plane\"\n"
       "point = [0, nan, 0]\nnormal = [0, 0, 1]\n",
       "walls[0].point"},
      {"[[fill]]\ntype = \"p\"\nregion = { min = [0, 0, 0], max = [0.1, 0.1, 0.1] }\ncount = 1\n"
       "velocity = [-inf, 0, 0]\n",
       "fill[0].velocity"},
  };
  for (const Bad& b : cases) {
    const std::string text = test::scene_text(fx, b.toml);
    // the line of the bad key: the last line starting with its name
    const std::string last = b.key.substr(b.key.rfind('.') + 1);
    const std::size_t at = text.rfind("\n" + last + " = ") + 1;
    const auto line = std::count(text.begin(), text.begin() + long(at), '\n') + 1;
    INFO(b.toml);
    CHECK_THROWS_WITH(
        read_scene_text(text, "bad.toml"),
        Contains("bad.toml:" + std::to_string(line) + ": " + b.key + ": ") && Contains("finite"));
  }
  // a material value too: the particle's own modulus
  std::string text = test::scene_text(fx, "");
  text.replace(text.find("youngs_modulus = 1e8"), 20, "youngs_modulus = nan");
  CHECK_THROWS_WITH(
      read_scene_text(text, "bad.toml"),
      Contains("bad.toml:") && Contains("materials[0].youngs_modulus") && Contains("finite"));
}
