// The exact predicates against a big-integer reference (exact_reference.h)
// on points built to be nearly coplanar or collinear, where the plain double
// determinant gets the sign wrong; and exact zeros, symmetry and scale.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "exact_reference.h"
#include "geometry/exact_predicates.h"

using namespace screwdem;

namespace {

int sign_of(double x) { return x > 0 ? 1 : x < 0 ? -1 : 0; }

// a point in the plane of a, b, c, rounded to doubles (so just off it),
// then moved by a few units in the last place
Vec3 nearly_in_plane(const Vec3& a, const Vec3& b, const Vec3& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2, 3);
  std::uniform_int_distribution<int> ulps(-2, 2);
  Vec3 d = a + u(rng) * (b - a) + u(rng) * (c - a);
  for (int k = 0; k < 3; ++k)
    for (int n = ulps(rng); n != 0; n += n > 0 ? -1 : 1)
      d[k] = std::nextafter(d[k], n > 0 ? 1e300 : -1e300);
  return d;
}

Vec3 random_point(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  return scale * Vec3(u(rng), u(rng), u(rng));
}

}  // namespace

TEST_CASE("orient3d agrees with exact integers where doubles get the sign wrong", "[predicates]") {
  std::mt19937_64 rng(7);
  int naive_wrong = 0, zeros = 0;
  for (int k = 0; k < 20000; ++k) {
    const double scale = k % 2 ? 1.0 : 0.05;  // metres and a screw's size
    const Vec3 a = random_point(rng, scale), b = random_point(rng, scale),
               c = random_point(rng, scale);
    const Vec3 d = nearly_in_plane(a, b, c, rng);
    const int exact = test::orient3d_reference(a, b, c, d);
    INFO("case " << k);
    REQUIRE(orient3d(a, b, c, d) == exact);
    if (sign_of(orient3d_double(a, b, c, d)) != exact) ++naive_wrong;
    if (exact == 0) ++zeros;
  }
  // the cases are hard: plain doubles fail on many of them
  CHECK(naive_wrong > 1000);
  WARN("double orient3d wrong in " << naive_wrong << " of 20000 nearly coplanar cases, " << zeros
                                   << " exactly coplanar");
}

TEST_CASE("a case where the double determinant is wrong: a point one ulp off a plane", "[predicates]") {
  // the plane x + y + z = 1 through a, b, c; d = (0.1, 0.2, 0.7) rounded is
  // just off it, on the side the integers say, whatever double arithmetic says
  const Vec3 a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
  const Vec3 d(0.1, 0.2, 0.7);
  const int exact = test::orient3d_reference(a, b, c, d);
  CHECK(exact != 0);  // 0.1 + 0.2 + 0.7 is not 1 in binary
  CHECK(orient3d(a, b, c, d) == exact);
  // far from the origin (the translated points are what is tested)
  const Vec3 t(1024 + 0.25, -2048, 512);
  CHECK(orient3d(a + t, b + t, c + t, d + t) ==
        test::orient3d_reference(a + t, b + t, c + t, d + t));
}

TEST_CASE("orient3d is exactly zero for coplanar dyadic points and odd under swaps", "[predicates]") {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> grid(-512, 512);
  for (int k = 0; k < 2000; ++k) {
    auto point = [&]() -> Vec3 { return Vec3(grid(rng), grid(rng), grid(rng)) / 1024.0; };
    const Vec3 a = point(), b = point(), c = point();
    // d = a + (b - a) / 2 + (c - a) / 4: exact in double
    const Vec3 d = a + 0.5 * (b - a) + 0.25 * (c - a);
    CHECK(orient3d(a, b, c, d) == 0);
    const Vec3 e = point();
    const int s = orient3d(a, b, c, e);
    CHECK(s == test::orient3d_reference(a, b, c, e));
    CHECK(orient3d(b, a, c, e) == -s);
    CHECK(orient3d(b, c, a, e) == s);
    // a power-of-two scale changes nothing
    CHECK(orient3d(a * 0x1p-60, b * 0x1p-60, c * 0x1p-60, e * 0x1p-60) == s);
    CHECK(orient3d(a * 0x1p60, b * 0x1p60, c * 0x1p60, e * 0x1p60) == s);
  }
}

TEST_CASE("orient2d agrees with exact integers on nearly collinear points", "[predicates]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), t(-2, 3);
  int naive_wrong = 0;
  for (int k = 0; k < 20000; ++k) {
    const double ax = u(rng), ay = u(rng), bx = u(rng), by = u(rng);
    const double s = t(rng);
    double cx = ax + s * (bx - ax), cy = ay + s * (by - ay);
    if (k % 3 == 0) cx = std::nextafter(cx, 2.0);
    const int exact = test::orient2d_reference(ax, ay, bx, by, cx, cy);
    REQUIRE(orient2d(ax, ay, bx, by, cx, cy) == exact);
    const double naive = (ax - cx) * (by - cy) - (ay - cy) * (bx - cx);
    if (sign_of(naive) != exact) ++naive_wrong;
  }
  CHECK(naive_wrong > 100);
  CHECK(orient2d(0, 0, 1, 1, 0.5, 0.5) == 0);
  CHECK(orient2d(0, 0, 1, 0, 0, 1) == 1);
}
