// Analytic wall shapes against their exact distances, and the body query
// (rotating frame, wall velocity).
#include <catch2/catch.hpp>
#include <cmath>

#include "core/random.h"
#include "geometry/analytic_shapes.h"
#include "geometry/body.h"

using namespace screwdem;

namespace {

SurfaceSample at(const Shape& s, const Vec3& p) {
  SurfaceSample out;
  REQUIRE(s.sample(p, 1e9, out));
  return out;
}

}  // namespace

TEST_CASE("a half space gives the signed distance and its normal", "[analytic_shapes]") {
  const HalfSpace h(Vec3(0, 0, 1), Vec3(0, 0, 2));
  CHECK(at(h, Vec3(5, 3, 4)).distance == Approx(3));
  CHECK(at(h, Vec3(5, 3, -1)).distance == Approx(-2));
  CHECK(at(h, Vec3(5, 3, 4)).normal.isApprox(Vec3::UnitZ()));
  SurfaceSample s;
  CHECK_FALSE(h.sample(Vec3(0, 0, 10), 1.0, s));  // farther than the reach
}

TEST_CASE("a rectangle with holes measures to its nearest point, rims included",
          "[analytic_shapes]") {
  // floor 0.1 x 0.1 with a slot 0.04 wide along s, and a half disc on the edge t = 0
  const Rectangle r(Vec3::Zero(), Vec3(0.1, 0, 0), Vec3(0, 0.1, 0),
                    RectangleHole{0.0, 0.05, 0.03, 0.07}, DiscHole{0.08, 0.0, 0.01});
  // above the plate
  CHECK(at(r, Vec3(0.08, 0.05, 0.002)).distance == Approx(0.002));
  // above the slot: the rim at t = 0.03 or 0.07
  const SurfaceSample slot = at(r, Vec3(0.02, 0.04, 0.002));
  CHECK(slot.distance == Approx(std::hypot(0.01, 0.002)));
  // above the disc hole: the rim of the disc
  const SurfaceSample disc = at(r, Vec3(0.08, 0.004, 0.0));
  CHECK(disc.distance == Approx(0.006));
  CHECK(disc.normal.isApprox(Vec3(0, -1, 0)));
  // beyond the rectangle's edge: the edge
  CHECK(at(r, Vec3(0.12, 0.05, 0.0)).distance == Approx(0.02));
  // beyond the edge the slot reaches (s < 0, in the slot's span): the slot's rim, not the
  // open edge (a bin floor's slot runs to the wall where the trough goes on)
  const SurfaceSample past_slot = at(r, Vec3(-0.001, 0.04, -0.002));
  CHECK(past_slot.distance == Approx(std::sqrt(0.001 * 0.001 + 0.01 * 0.01 + 0.002 * 0.002)));
}

TEST_CASE("a cylindrical shell and a trough measure radially, with their rims",
          "[analytic_shapes]") {
  const CylinderShell tube(Vec3::Zero(), Vec3(0.2, 0, 0), 0.02, Vec3::UnitZ(), M_PI);
  CHECK(at(tube, Vec3(0.1, 0.005, 0)).distance == Approx(0.015));
  CHECK(at(tube, Vec3(0.1, 0.005, 0)).normal.isApprox(Vec3(0, -1, 0)));  // toward the inside
  CHECK(at(tube, Vec3(0.25, 0, 0.02)).distance == Approx(0.05));          // past the end: the rim
  // trough: the lower half only (opening up)
  const CylinderShell trough(Vec3::Zero(), Vec3(0.2, 0, 0), 0.02, Vec3(0, 0, -1), M_PI / 2);
  CHECK(at(trough, Vec3(0.1, 0, -0.01)).distance == Approx(0.01));
  // above the axis, the nearest points are the rims at y = +-R, z = 0
  CHECK(at(trough, Vec3(0.1, 0, 0.01)).distance == Approx(std::hypot(0.02, 0.01)));
  // a shell that does not own its edges leaves them to the part it meets
  const CylinderShell seamed(Vec3::Zero(), Vec3(0.2, 0, 0), 0.02, Vec3(0, 0, -1), M_PI / 2,
                             ShellRims{false, true, false});
  SurfaceSample s;
  CHECK_FALSE(seamed.sample(Vec3(0.1, 0.019, 0.001), 1.0, s));   // nearest: a straight rim
  CHECK_FALSE(seamed.sample(Vec3(-0.001, 0.0, -0.019), 1.0, s)); // nearest: the start rim
  CHECK(seamed.sample(Vec3(0.201, 0.0, -0.019), 1.0, s));        // the end rim is its own
  CHECK(seamed.sample(Vec3(0.1, 0.0, -0.019), 1.0, s));          // the face, of course
}

TEST_CASE("a solid cylinder gives the exact capped-cylinder signed distance",
          "[analytic_shapes]") {
  const SolidCylinder shaft(Vec3::Zero(), Vec3(0.3, 0, 0), 0.006);
  Random rng(3);
  for (int k = 0; k < 1000; ++k) {
    const Vec3 p = rng.uniform(Vec3(-0.05, -0.03, -0.03), Vec3(0.35, 0.03, 0.03));
    const double r = std::hypot(p.y(), p.z());
    const double dr = r - 0.006, da = std::max(-p.x(), p.x() - 0.3);
    const double exact = (dr > 0 && da > 0) ? std::hypot(dr, da) : std::max(dr, da);
    CHECK(at(shaft, p).distance == Approx(exact).margin(1e-15));
  }
}

TEST_CASE("a body turning about an axis reports the wall velocity omega x r at the contact",
          "[analytic_shapes]") {
  Body b;
  b.parts.push_back(std::make_shared<SolidCylinder>(Vec3(-0.1, 0, 0), Vec3(0.1, 0, 0), 0.006));
  b.motion.kind = Motion::Kind::rotation;
  b.motion.axis_direction = Vec3::UnitX();
  b.motion.speed = 2 * M_PI * 600 / 60;  // 600 rpm
  Random rng(5);
  for (double angle : {0.0, 0.3, 2.0, 1e4}) {
    const BodyPose pose = BodyPose::of(b.motion, angle, b.motion.speed);
    for (int k = 0; k < 50; ++k) {
      const Vec3 p(rng.uniform(-0.05, 0.05), rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02));
      WallSample s;
      REQUIRE(query_wall(b, pose, *b.parts[0], p, 1.0, s));
      // a cylinder about its own axis looks the same at every angle
      CHECK(s.distance == Approx(std::hypot(p.y(), p.z()) - 0.006).margin(1e-12));
      const Vec3 expected = b.motion.speed * Vec3::UnitX().cross(s.point);
      CHECK((s.velocity - expected).norm() <= 1e-12 * (1 + expected.norm()));
    }
  }
}
