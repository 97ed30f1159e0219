// The study's microscopic measure against a closed form: the total normal
// contact force in a box (in |mg|) of a static stack, whose contacts each
// carry the weight above them.
#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "dem/simulation.h"
#include "feeder/measurements.h"
#include "support.h"

using namespace screwdem;

namespace {

constexpr double kR = 0.002, kG = 9.81;
const double kMass = 2500 * 4.0 / 3.0 * M_PI * kR * kR * kR;
// E* of two glass bodies (E = 1e8 Pa, nu = 0.3): E / (2 (1 - nu^2))
const double kEstar = 1e8 / (2 * (1 - 0.09));

}  // namespace

TEST_CASE("a box's contact force is the sum of a static stack's loads, N (N - 1) / 2 |mg|",
          "[measure]") {
  // four particles stacked on a floor at their Hertz static overlaps: the
  // contact between particles k and k + 1 (k from 1 at the bottom) carries
  // the N - k weights above it, so the pair contacts sum to 3 + 2 + 1 = 6
  // |mg|; the floor's contact (4 |mg|) is a wall's and not in the measure
  constexpr int kN = 4;
  std::ostringstream text;
  text.precision(17);
  text << "[domain]\nmin = [-0.05, -0.05, -0.01]\nmax = [0.05, 0.05, 0.05]\n"
       << "[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"plane\"\n"
       << "point = [0, 0, 0]\nnormal = [0, 0, 1]\n"
       << "[initial_overlap]\nallowed = true\nmax = 1e-5\n";
  std::vector<double> z(kN);  // the centres' heights, m
  z[0] = kR - test::hertz_static_overlap(kN * kMass * kG, kEstar, kR);
  for (int k = 1; k < kN; ++k) z[k] = z[k - 1] + 2 * kR - test::hertz_static_overlap((kN - k) * kMass * kG, kEstar, kR / 2);
  for (double h : z) text << "[[particles]]\ntype = \"p\"\nposition = [0, 0, " << h << "]\n";
  test::TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(fx, text.str());
  Simulation sim(scene, 1);
  REQUIRE(sim.state().particles.size() == kN);

  // every pair contact; the contact between the second and third only (at
  // z[1] + R); the floor's contact point alone (none: a wall's)
  MeasureSpec spec;
  spec.boxes = {{"stack", Aabb::from(Vec3(-0.01, -0.01, 0.0), Vec3(0.01, 0.01, 0.02))},
                {"middle", Aabb::from(Vec3(-0.01, -0.01, z[1]), Vec3(0.01, 0.01, z[2]))},
                {"floor", Aabb::from(Vec3(-0.01, -0.01, -0.001), Vec3(0.01, 0.01, 0.001))}};
  Measurements m(scene, spec, ScrewContext{});
  REQUIRE(m.where().box_forces.size() == 3);
  const auto measured = [&]() {
    std::vector<double> values;
    m.sample(sim.state(), values);
    return std::vector<double>{values[m.where().box_forces[0]], values[m.where().box_forces[1]],
                               values[m.where().box_forces[2]]};
  };
  for (double t : {0.0, 0.02}) {
    sim.run_until(t);
    const std::vector<double> f = measured();
    INFO("at " << t << " s: stack " << f[0] << ", middle " << f[1] << ", floor " << f[2] << " |mg|");
    // at rest the stack keeps its loads (the weight of a particle is |mg|)
    CHECK(f[0] == Approx(kN * (kN - 1) / 2.0).epsilon(1e-6));
    CHECK(f[1] == Approx(kN - 2.0).epsilon(1e-6));
    CHECK(f[2] == 0.0);
  }
}

TEST_CASE("a velocity field of more cells than it may hold is refused by its key", "[measure]") {
  // a cell of 1e-7 m once overflowed each axis's count, and the wrapped
  // product passed the limit until the allocation failed
  const Scene scene = test::make_scene({}, "[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n");
  MeasureSpec spec;
  spec.velocity_field.enabled = true;
  spec.velocity_field.cell = 1e-7;
  CHECK_THROWS_WITH(Measurements(scene, spec, ScrewContext{}),
                    Catch::Contains("measure.velocity_field.cell = 1e-07 m makes 1e+18 cells"));
  spec.velocity_field.cell = 0.005;
  CHECK_NOTHROW(Measurements(scene, spec, ScrewContext{}));
}
