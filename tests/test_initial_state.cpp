// What particles start with: explicit particles (a static load that starts
// at its Hertz overlaps stays still; overlaps refused unless stated), and a
// fill's velocity spread and spin (seeded statistics).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "dem/simulation.h"
#include "support.h"

using namespace screwdem;
using Catch::Matchers::Contains;
using test::TestEffects;

namespace {

constexpr double kR = 0.002, kG = 9.81;
const double kMass = 2500 * 4.0 / 3.0 * M_PI * kR * kR * kR;
// E* of two glass bodies (E = 1e8 Pa, nu = 0.3): E / (2 (1 - nu^2))
const double kEstar = 1e8 / (2 * (1 - 0.09));

const std::string kFloor =
    "[domain]\nmin = [-0.05, -0.05, -0.01]\nmax = [0.05, 0.05, 0.05]\n"
    "[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\n";

// Hertz F = 4/3 E* sqrt(R*) delta^(3/2) solved for delta
double hertz_overlap(double force, double r_star) {
  return test::hertz_static_overlap(force, kEstar, r_star);
}

std::string particle(const Vec3& x, const std::string& more = "") {
  std::ostringstream s;
  s.precision(17);
  s << "[[particles]]\ntype = \"p\"\nposition = [" << x.x() << ", " << x.y() << ", " << x.z()
    << "]\n" << more;
  return s.str();
}

std::string start_error(const std::string& extra) {
  try {
    const Scene scene = test::make_scene({}, extra);
    Simulation sim(scene, 1);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("two particles stacked on a wall at their Hertz static overlaps stay still",
          "[initial_state]") {
  // the lower contact carries both weights on a wall (R* = R), the upper
  // one weight between two spheres (R* = R / 2)
  const double wall = hertz_overlap(2 * kMass * kG, kR);
  const double pair = hertz_overlap(kMass * kG, kR / 2);
  const double z1 = kR - wall, z2 = z1 + 2 * kR - pair;
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(
      fx, kFloor + "[initial_overlap]\nallowed = true\nmax = 1e-5\n" + particle({0, 0, z1}) +
              particle({0, 0, z2}));
  Simulation sim(scene, 1);
  const Particles& p = sim.state().particles;
  REQUIRE(p.size() == 2);
  // at t = 0 the contact forces (p.force, gravity apart) balance the
  // weights: the closed form to its rounding
  for (std::size_t i = 0; i < 2; ++i)
    CHECK((p.force[i] + kMass * Vec3(0, 0, -kG)).norm() < 1e-9 * kMass * kG);
  // and the floor (body 0) carries both weights: the particles' load on it
  const Vec3 weights = 2 * kMass * Vec3(0, 0, -kG);
  CHECK((sim.state().body_force[0] - weights).norm() < 1e-9 * kMass * kG);
  sim.run_until(0.05);
  CHECK((sim.state().body_force[0] - weights).norm() < 1e-4 * kMass * kG);
  // a start a hundredth of the overlap off would swing by that much; this one stays
  CHECK(std::abs(p.position[0].z() - z1) < 1e-4 * pair);
  CHECK(std::abs(p.position[1].z() - z2) < 1e-4 * pair);
  CHECK(p.velocity[0].norm() < 1e-6);
  CHECK(p.velocity[1].norm() < 1e-6);

  // the same stack started touching, without the overlaps, falls by them
  const Scene touching = test::make_scene(fx, kFloor + particle({0, 0, kR}) + particle({0, 0, 3 * kR}));
  Simulation dropped(touching, 1);
  dropped.run_until(0.05);
  CHECK(dropped.state().particles.position[1].z() == Approx(z2).epsilon(1e-3));
  CHECK(std::abs(dropped.state().particles.position[1].z() - 3 * kR) > 0.9 * (wall + pair));
}

TEST_CASE("explicit particles that overlap are refused naming both unless the scene allows it",
          "[initial_state]") {
  const std::string two = kFloor + particle({0, 0, 0.01}) + particle({0, 0, 0.0139});
  const std::string e = start_error(two);
  // both named by their scene lines, with the overlap
  CHECK_THAT(e, Contains("particles test.toml:"));
  CHECK_THAT(e, Contains(" and test.toml:"));
  CHECK_THAT(e, Contains("overlap by 0.0001 m"));
  CHECK_THAT(e, Contains("[initial_overlap] allowed = true"));
  CHECK(start_error(two + "[initial_overlap]\nallowed = true\n") == "no error");
  // a stated limit refuses what goes past it
  CHECK_THAT(start_error(two + "[initial_overlap]\nallowed = true\nmax = 5e-5\n"),
             Contains("deeper than [initial_overlap] max"));
  // touching, not overlapping, needs no permission
  CHECK(start_error(kFloor + particle({0, 0, 0.01}) + particle({0, 0, 0.0141})) == "no error");
}

TEST_CASE("an explicit particle in a wall or outside the domain is refused naming it",
          "[initial_state]") {
  CHECK_THAT(start_error(kFloor + particle({0.01, 0, 0.0015})),
             Contains("overlaps wall 'floor'"));
  CHECK_THAT(start_error(kFloor + particle({0.01, 0, 0.2})), Contains("outside the domain"));
  CHECK_THAT(start_error(kFloor + "[[particles]]\ntype = \"q\"\nposition = [0, 0, 0.01]\n"),
             Contains("no particle type named \"q\""));
}

TEST_CASE("explicit particles start with their velocity and spin and fills place around them",
          "[initial_state]") {
  const Scene scene = test::make_scene(
      {}, "[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n" +
              particle({0.05, 0.05, 0.05}, "velocity = [0.1, 0, 0]\nangular_velocity = [0, 0, 30]\n") +
              "[[fill]]\ntype = \"p\"\nregion = { min = [0.04, 0.04, 0.04], max = [0.06, 0.06, 0.06] }\n"
              "count = 50\n");
  Simulation sim(scene, 1);
  const Particles& p = sim.state().particles;
  REQUIRE(p.size() == 51);
  // the scene's own particle first (id 0), wherever the lists' sort put it
  const std::size_t first = static_cast<std::size_t>(
      std::find(p.id.begin(), p.id.end(), std::uint64_t{0}) - p.id.begin());
  REQUIRE(first < p.size());
  CHECK(p.position[first] == Vec3(0.05, 0.05, 0.05));
  CHECK(p.velocity[first] == Vec3(0.1, 0, 0));
  CHECK(p.angular_velocity[first] == Vec3(0, 0, 30));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (i != first) CHECK((p.position[i] - p.position[first]).norm() >= 2 * kR);
}

TEST_CASE("a fill's velocity spread and spin have the stated mean and deviation and are seeded",
          "[initial_state]") {
  const std::string fill =
      "[domain]\nmin = [0, 0, 0]\nmax = [0.5, 0.5, 0.5]\n"
      "[[fill]]\ntype = \"p\"\nregion = { min = [0.01, 0.01, 0.01], max = [0.49, 0.49, 0.49] }\n"
      "count = 4000\nvelocity = [0, 0, -1]\nvelocity_spread = 0.2\n"
      "angular_velocity = [5, 0, 0]\nangular_velocity_spread = 10\n";
  const Scene scene = test::make_scene({}, fill);
  Simulation sim(scene, 1);
  const Particles& p = sim.state().particles;
  REQUIRE(p.size() == 4000);
  const double n = static_cast<double>(p.size());
  Vec3 mean_v = Vec3::Zero(), mean_w = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    mean_v += p.velocity[i] / n;
    mean_w += p.angular_velocity[i] / n;
  }
  Vec3 var_v = Vec3::Zero(), var_w = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    var_v += (p.velocity[i] - mean_v).cwiseAbs2() / (n - 1);
    var_w += (p.angular_velocity[i] - mean_w).cwiseAbs2() / (n - 1);
  }
  // the mean within 4 standard errors (sigma / sqrt n); the deviation within
  // 4 of its standard errors (sigma / sqrt(2 n): about 1.1 % for n = 4000)
  for (int k = 0; k < 3; ++k) {
    CHECK(std::abs(mean_v[k] - Vec3(0, 0, -1)[k]) < 4 * 0.2 / std::sqrt(n));
    CHECK(std::abs(mean_w[k] - Vec3(5, 0, 0)[k]) < 4 * 10 / std::sqrt(n));
    CHECK(std::sqrt(var_v[k]) == Approx(0.2).epsilon(4 / std::sqrt(2 * n)));
    CHECK(std::sqrt(var_w[k]) == Approx(10).epsilon(4 / std::sqrt(2 * n)));
  }
  // the same seed gives the same particles, another seed others
  Simulation again(scene, 1);
  CHECK(again.state().particles.velocity == p.velocity);
  std::string text = test::scene_text({}, fill);
  text.replace(text.find("threads = 1\n"), 12, "threads = 1\nseed = 2\n");
  const Scene reseeded = read_scene_text(text, "seed2.toml");
  Simulation other(reseeded, 1);
  CHECK(other.state().particles.velocity != p.velocity);
}

TEST_CASE("a fill without a spread gives every particle exactly its velocity and spin",
          "[initial_state]") {
  const Scene scene = test::make_scene(
      {}, "[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n"
          "[[fill]]\ntype = \"p\"\nregion = { min = [0.01, 0.01, 0.01], max = [0.09, 0.09, 0.09] }\n"
          "count = 100\nvelocity = [0, 0.5, 0]\nangular_velocity = [0, 0, -20]\n");
  Simulation sim(scene, 1);
  REQUIRE(sim.state().particles.size() == 100);
  for (std::size_t i = 0; i < sim.state().particles.size(); ++i) {
    CHECK(sim.state().particles.velocity[i] == Vec3(0, 0.5, 0));
    CHECK(sim.state().particles.angular_velocity[i] == Vec3(0, 0, -20));
  }
}
