// The blade along its turn angle: helix, pitch profile, radius pattern,
// transitions, handedness and the tip radius r(theta, s).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "io/design_file.h"
#include "screws/blade_profile.h"
#include "screws/design.h"

using namespace screwdem;

namespace {

constexpr double kPi = std::numbers::pi;

ScrewDesign study(const std::string& name) {
  return read_design_file(std::string(SCREWDEM_SOURCE_DIR) + "/screws/designs/" + name + ".toml");
}

}  // namespace

TEST_CASE("a constant pitch gives a helix of that pitch", "[screws]") {
  const ScrewDesign a = study("A");
  const BladeProfile b = blade_profiles(a).front();
  CHECK(b.total_angle == Approx(16 * kPi));
  CHECK(b.mid_start == Approx(-0.148));
  for (double phi : {0.0, 1.0, 7.5, 50.0}) {
    CHECK(b.axial(phi) == Approx(-0.148 + 0.036 * phi / (2 * kPi)));
    CHECK(b.axial_rate(phi) == Approx(0.036 / (2 * kPi)));
    CHECK(b.phi_at_axial(b.axial(phi)) == Approx(phi).margin(1e-12));
    CHECK(b.radius(phi) == Approx(0.019));
  }
  CHECK(b.pieces.size() == 1);
  CHECK(b.knots().size() == 2);
}

TEST_CASE("a pitch profile is integrated exactly and inverted", "[screws]") {
  const ScrewDesign d = study("D");
  // pitch 24 mm at -150 mm rising linearly to 36 mm at 0, then constant
  CHECK(pitch_at(d, -0.2) == Approx(0.024));
  CHECK(pitch_at(d, -0.075) == Approx(0.030));
  CHECK(pitch_at(d, 0.1) == Approx(0.036));
  // turns over the ramp: integral of ds / (p0 + k s) = ln(p1 / p0) / k
  const double k = 0.012 / 0.150;
  CHECK(turns_between(d, -0.150, 0.0) == Approx(std::log(0.036 / 0.024) / k));
  CHECK(turns_between(d, 0.0, 0.036) == Approx(1.0));
  CHECK(turns_between(d, -0.2, -0.176) == Approx(1.0));
  // numerically, across the profile's points
  double n = 0;
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) {
    const double s = -0.17 + 0.3 * (i + 0.5) / steps;
    n += 0.3 / steps / pitch_at(d, s);
  }
  CHECK(turns_between(d, -0.17, 0.13) == Approx(n).epsilon(1e-9));
  for (double s0 : {-0.3, -0.149, -0.05, 0.02})
    for (double turns : {-2.0, 0.3, 1.0, 5.5})
      CHECK(turns_between(d, s0, axial_after_turns(d, s0, turns)) == Approx(turns));
  // the blade's rate follows the local pitch
  const BladeProfile b = blade_profiles(d).front();
  CHECK(b.axial_rate(0) == Approx(pitch_at(d, b.mid_start) / (2 * kPi)));
  CHECK(b.axial(b.total_angle) + 0.001 == Approx(0.141));
}

TEST_CASE("screw B: 19 mm on the first half of every turn, 9 mm on the second", "[screws]") {
  const BladeProfile b = blade_profiles(study("B")).front();
  CHECK(b.pieces.size() == 16);
  CHECK(b.steps().size() == 15);
  for (int n = 0; n < 8; ++n) {
    CHECK(b.radius(2 * kPi * n + 0.5 * kPi) == Approx(0.019));
    CHECK(b.radius(2 * kPi * n + 1.5 * kPi) == Approx(0.009));
  }
  // one-sided values at a sharp step
  CHECK(b.radius_before(kPi) == Approx(0.019));
  CHECK(b.radius_after(kPi) == Approx(0.009));
  CHECK(b.radius_before(2 * kPi) == Approx(0.009));
  CHECK(b.radius_after(2 * kPi) == Approx(0.019));
}

TEST_CASE("screw C: the asymmetric pitch on every second turn", "[screws]") {
  const BladeProfile b = blade_profiles(study("C")).front();
  for (int n = 0; n < 8; ++n) {
    CHECK(b.radius(2 * kPi * n + 0.5 * kPi) == Approx(0.019));
    CHECK(b.radius(2 * kPi * n + 1.5 * kPi) == Approx(n % 2 == 0 ? 0.009 : 0.019));
  }
  // steps at pi (19 -> 9) and at the end of each asymmetric turn (9 -> 19)
  CHECK(b.steps().size() == 8);
}

TEST_CASE("the tip radius r(theta, s) gives the tip heights above and below the axis", "[screws]") {
  // body angle 90 degrees is +z, 270 degrees is -z (zero direction +y, axis +x)
  const ScrewDesign b = study("B");
  const ScrewDesign c = study("C");
  for (double s = -0.140; s < 0.135; s += 0.005) {
    CHECK(blade_tip_radius(b, 0.5 * kPi, s) == Approx(0.019));
    CHECK(blade_tip_radius(b, 1.5 * kPi, s) == Approx(0.009));
    CHECK(blade_tip_radius(c, 0.5 * kPi, s) == Approx(0.019));
  }
  // screw C below the axis: short on even turns, long on odd turns
  const BladeProfile pc = blade_profiles(c).front();
  for (int n = 0; n < 8; ++n) {
    const double s = pc.axial(2 * kPi * n + 1.5 * kPi);
    CHECK(blade_tip_radius(c, 1.5 * kPi, s + 0.003) == Approx(n % 2 == 0 ? 0.009 : 0.019));
  }
  // the nearest crossing is found for any angle
  const BladeCrossing x = nearest_blade_crossing(blade_profiles(b), 0.3, 0.0);
  CHECK(x.flight == 0);
  CHECK(std::abs(x.axial) <= 0.018 + 1e-12);
  CHECK(std::fmod(x.phi, 2 * kPi) == Approx(0.3));
}

TEST_CASE("handedness: a right-handed blade advances toward +axis as theta grows", "[screws]") {
  ScrewDesign d = study("A");
  const BladeProfile right = blade_profiles(d).front();
  // right: theta = phi, and s grows with phi
  CHECK(right.body_angle(1.0) == Approx(1.0));
  CHECK(right.axial(1.1) > right.axial(1.0));
  d.handedness = Handedness::left;
  const BladeProfile left = blade_profiles(d).front();
  CHECK(left.body_angle(1.0) == Approx(-1.0));
  CHECK(left.axial(1.1) > left.axial(1.0));  // s still grows along the blade, theta falls
  // conveying: a right-handed screw turning at omega > 0 about +x pushes toward -x
  const ScrewDesign a = study("A");
  const double omega = 600 * 2 * kPi / 60;
  CHECK(conveying_velocity(a, omega, 0.0) == Approx(-0.036 * 10));
  CHECK(conveying_velocity(a, -omega, 0.0) == Approx(0.036 * 10));
  CHECK(conveying_velocity(d, omega, 0.0) == Approx(0.036 * 10));
}

TEST_CASE("a left-handed asymmetric blade keeps its pattern in body angle", "[screws]") {
  ScrewDesign d = study("B");
  d.handedness = Handedness::left;
  const BladeProfile b = blade_profiles(d).front();
  for (int n = 0; n < 8; ++n) {
    // theta = -phi: phi in (pi, 2 pi) is theta in (0, pi), the long half
    CHECK(b.radius(2 * kPi * n + 0.5 * kPi) == Approx(0.009));
    CHECK(b.radius(2 * kPi * n + 1.5 * kPi) == Approx(0.019));
  }
  CHECK(blade_tip_radius(d, 0.5 * kPi, 0.0) == Approx(0.019));
  CHECK(blade_tip_radius(d, 1.5 * kPi, 0.0) == Approx(0.009));
}

TEST_CASE("two flights: the second starts half a turn round", "[screws]") {
  ScrewDesign d = study("B");
  d.flights = 2;
  const auto blades = blade_profiles(d);
  REQUIRE(blades.size() == 2);
  CHECK(blades[1].theta0 == Approx(kPi));
  // the pattern is in body angle, so both flights are long on the +z side
  CHECK(blades[1].radius(0.5 * kPi) == Approx(0.009));  // theta = 1.5 pi
  CHECK(blades[1].radius(1.5 * kPi) == Approx(0.019));  // theta = 2.5 pi
  // the blades alternate along a line, half a pitch apart
  const BladeCrossing x0 = nearest_blade_crossing(blades, 0.5 * kPi, 0.0);
  const BladeCrossing x1 = nearest_blade_crossing(blades, 0.5 * kPi, x0.axial + 0.018);
  CHECK(x1.flight != x0.flight);
  CHECK(x1.axial - x0.axial == Approx(0.018));
}

TEST_CASE("transitions blend the radius smoothly over the given fraction of a turn", "[screws]") {
  ScrewDesign d = study("B");
  d.transition = 0.1;
  const BladeProfile b = blade_profiles(d).front();
  const double w = 0.1 * kPi;  // half width in radians
  CHECK(b.half_blend == Approx(w));
  CHECK(b.steps().empty());
  CHECK(b.radius(kPi) == Approx(0.014));      // half way at the step
  CHECK(b.radius(kPi - w) == Approx(0.019));  // starts at the long radius
  CHECK(b.radius(kPi + w) == Approx(0.009));  // ends at the short radius
  CHECK(b.radius(kPi - 1.01 * w) == Approx(0.019));
  CHECK(b.radius_slope(kPi) == Approx(-0.010 * kPi / (4 * w)));
  // continuous and monotone through the blend
  double prev = b.radius(kPi - w);
  for (int i = 1; i <= 100; ++i) {
    const double r = b.radius(kPi - w + 2 * w * i / 100);
    CHECK(r <= prev + 1e-15);
    CHECK(prev - r < 0.010 * 0.04);
    prev = r;
  }
  // knots at both ends of every blend, and at the blade ends
  CHECK(b.knots().size() == 2 + 2 * 15);
}
