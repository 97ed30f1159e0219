// The study's blade area per pitch, the design integrals and mesh integrals.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>

#include "io/design_file.h"
#include "screws/blade_profile.h"
#include "screws/design.h"
#include "screws/screw_metrics.h"

using namespace screwdem;

namespace {

constexpr double kPi = std::numbers::pi;

ScrewDesign study(const std::string& name) {
  return read_design_file(std::string(SCREWDEM_SOURCE_DIR) + "/screws/designs/" + name + ".toml");
}

}  // namespace

TEST_CASE("blade area per pitch: A > C > B with the expected values", "[screws]") {
  // projected on a plane normal to the axis, per turn: integral of (R^2 - r_s^2) / 2 dtheta
  const double rs2 = 0.006 * 0.006, l2 = 0.019 * 0.019, s2 = 0.009 * 0.009;
  const double a_expect = kPi * (l2 - rs2);                                 // 1021.0 mm^2
  const double b_expect = 0.5 * kPi * (l2 - rs2) + 0.5 * kPi * (s2 - rs2);  // 581.2 mm^2
  const double c_expect = 0.5 * (a_expect + b_expect);  // 801.1 mm^2 (8 turns: 4 of each)
  const double a = blade_area_per_pitch(study("A"));
  const double b = blade_area_per_pitch(study("B"));
  const double c = blade_area_per_pitch(study("C"));
  CHECK(a == Approx(a_expect).epsilon(1e-12));
  CHECK(b == Approx(b_expect).epsilon(1e-12));
  CHECK(c == Approx(c_expect).epsilon(1e-12));
  CHECK(a * 1e6 == Approx(1021.0).margin(0.05));
  CHECK(b * 1e6 == Approx(581.2).margin(0.05));
  CHECK(c * 1e6 == Approx(801.1).margin(0.05));
  CHECK(a > c);
  CHECK(c > b);
  WARN("blade area per pitch (mm^2): A " << a * 1e6 << ", B " << b * 1e6 << ", C " << c * 1e6
                                         << ", D " << blade_area_per_pitch(study("D")) * 1e6);
}

TEST_CASE("blade integrals of screw B", "[screws]") {
  const BladeIntegrals b = blade_integrals(study("B"));
  const double t = 0.002;
  CHECK(b.turns == Approx(8));
  // a slab t thick along the axis: t times the projected area, 8 turns of a
  // long half (R = 19 mm) and a short half (9 mm) over the 6 mm shaft
  const double per_turn = 0.5 * kPi * (0.019 * 0.019 - 0.006 * 0.006) +
                          0.5 * kPi * (0.009 * 0.009 - 0.006 * 0.006);
  CHECK(b.volume == Approx(t * 8 * per_turn).epsilon(1e-12));
  // 15 steps of 10 mm across the thickness; it starts on a long half and ends on a short one
  CHECK(b.step_area == Approx(15 * t * 0.010));
  CHECK(b.end_area == Approx(t * (0.019 - 0.006) + t * (0.009 - 0.006)));
  CHECK(b.rim_area == Approx(t * 8 * kPi * (0.019 + 0.009)));
  CHECK(b.root_area == Approx(t * 0.006 * 16 * kPi));
}

TEST_CASE("a blended transition changes the area per pitch as the blend says", "[screws]") {
  // a cosine blend is symmetric about the step, so R^2 gains on one side what it loses
  // on the other only to first order: check against a direct sum instead
  ScrewDesign d = study("B");
  d.transition = 0.1;
  const BladeProfile p = blade_profiles(d).front();
  double sum = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double r = p.radius(p.total_angle * (i + 0.5) / n);
    sum += 0.5 * (r * r - 0.006 * 0.006) * p.total_angle / n;
  }
  CHECK(blade_integrals(d).projected_area == Approx(sum).epsilon(1e-7));
}

TEST_CASE("two flights double the blade area per pitch", "[screws]") {
  ScrewDesign d = study("A");
  const double one = blade_area_per_pitch(d);
  d.flights = 2;
  CHECK(blade_area_per_pitch(d) == Approx(2 * one));
}

TEST_CASE("mesh integrals of a unit cube", "[screws]") {
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i) cube.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // two triangles per face, counter-clockwise seen from outside
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const MeshIntegrals m = mesh_integrals(cube);
  CHECK(m.volume == Approx(1.0));
  CHECK(m.area == Approx(6.0));
}

TEST_CASE("screw integrals add the shaft cylinder to the blade", "[screws]") {
  const ScrewDesign a = study("A");
  const BladeIntegrals b = blade_integrals(a);
  const ScrewIntegrals s = screw_integrals(a);
  // closed forms for screw A (R = 19 mm on every turn, pitch 36 mm, blade
  // 2 mm thick along the axis, shaft r_s = 6 mm and 300 mm long, N turns):
  // the shaft's cylinder, less the blade's root, plus the blade's two
  // helicoid faces, its rim and its two ends
  const double rs = 0.006, R = 0.019, t = 0.002, L = 0.300, n = a.blade_turns;
  const double c = 0.036 / (2 * kPi);  // m a radian along the axis
  // the area of a helicoid face from the axis to r, a radian's worth
  const auto face = [c](double r) {
    const double q = std::sqrt(r * r + c * c);
    return 0.5 * (r * q + c * c * std::log(r + q));
  };
  const double blade_volume = t * n * kPi * (R * R - rs * rs);
  CHECK(b.volume == Approx(blade_volume).epsilon(1e-12));
  CHECK(s.volume == Approx(kPi * rs * rs * L + blade_volume).epsilon(1e-12));
  const double faces = 2 * 2 * kPi * n * (face(R) - face(rs));
  const double rim = t * 2 * kPi * R * n, ends = 2 * t * (R - rs), root = t * rs * 2 * kPi * n;
  CHECK(s.area == Approx(2 * kPi * rs * rs + 2 * kPi * rs * L - root + faces + rim + ends)
                      .epsilon(1e-9));
}
