// The exact triangle-pair test: constructed cases with known answers
// (crossing, touching, shared corner, shared edge, coplanar overlap, points
// one ulp off a plane), and random triangles on a small integer grid (many
// touching and coplanar pairs) against a separating-axis test in exact
// integer arithmetic.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "exact_reference.h"
#include "geometry/triangle_intersection.h"

using namespace screwdem;

namespace {

// a triangle whose corners have their own ids (nothing shared) unless given
MeshTriangle tri(const Vec3& a, const Vec3& b, const Vec3& c, std::array<std::uint32_t, 3> id) {
  return MeshTriangle{{a, b, c}, id};
}

bool meet(const MeshTriangle& p, const MeshTriangle& q) {
  const int pa = projection_axis(p), qa = projection_axis(q);
  REQUIRE(pa >= 0);
  REQUIRE(qa >= 0);
  const bool pq = triangles_intersect(p, pa, q, qa);
  CHECK(triangles_intersect(q, qa, p, pa) == pq);  // symmetric
  return pq;
}

const Vec3 O(0, 0, 0), X(1, 0, 0), Y(0, 1, 0);

}  // namespace

TEST_CASE("triangles that cross or touch or stay apart with nothing shared", "[triangle_intersection]") {
  const MeshTriangle floor = tri(O, 2 * X, 2 * Y, {0, 1, 2});
  // a vertical triangle through the floor's interior
  CHECK(meet(floor, tri({0.5, 0.5, -1}, {0.5, 0.5, 1}, {0.6, 0.4, 1}, {3, 4, 5})));
  // the same lifted clear of it
  CHECK_FALSE(meet(floor, tri({0.5, 0.5, 0.1}, {0.5, 0.5, 1}, {0.6, 0.4, 1}, {3, 4, 5})));
  // a corner resting on the floor's interior: touching is meeting
  CHECK(meet(floor, tri({0.5, 0.5, 0}, {0.5, 0.5, 1}, {0.6, 0.4, 1}, {3, 4, 5})));
  // a corner on the floor's edge, and on its corner (other ids)
  CHECK(meet(floor, tri({1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {3, 4, 5})));
  CHECK(meet(floor, tri({0, 0, 0}, {-1, 0, 1}, {-1, -1, 1}, {3, 4, 5})));
  // crossing edges: a triangle through the floor's edge from below
  CHECK(meet(floor, tri({1, -1, -1}, {1, 1, 1}, {1, -1, 1}, {3, 4, 5})));
  // beside the floor, in a crossing plane that misses it
  CHECK_FALSE(meet(floor, tri({3, 3, -1}, {3, 3, 1}, {4, 3, 1}, {3, 4, 5})));
}

TEST_CASE("coplanar triangles overlap or contain or touch or stay apart", "[triangle_intersection]") {
  const MeshTriangle a = tri(O, 2 * X, 2 * Y, {0, 1, 2});
  CHECK(meet(a, tri({0.5, 0.5, 0}, {3, 0.5, 0}, {0.5, 3, 0}, {3, 4, 5})));        // overlap
  CHECK(meet(a, tri({0.1, 0.1, 0}, {0.5, 0.1, 0}, {0.1, 0.5, 0}, {3, 4, 5})));    // inside
  CHECK(meet(a, tri({-1, -1, 0}, {5, -1, 0}, {-1, 5, 0}, {3, 4, 5})));            // around
  CHECK(meet(a, tri({2, 0, 0}, {3, 0, 0}, {3, 1, 0}, {3, 4, 5})));                // corner on corner
  CHECK(meet(a, tri({1, 1, 0}, {2, 2, 0}, {1, 3, 0}, {3, 4, 5})));                // corner on edge
  CHECK_FALSE(meet(a, tri({1.1, 1.1, 0}, {2, 2, 0}, {1.1, 3, 0}, {3, 4, 5})));    // just apart
  CHECK_FALSE(meet(a, tri({3, 3, 0}, {4, 3, 0}, {3, 4, 0}, {3, 4, 5})));
}

TEST_CASE("neighbours sharing a corner meet only beyond it", "[triangle_intersection]") {
  const MeshTriangle a = tri(O, X, Y, {0, 1, 2});
  // a fan around the shared corner 0: apart
  CHECK_FALSE(meet(a, tri(O, -X, {0, 0, 1}, {0, 3, 4})));
  CHECK_FALSE(meet(a, tri(O, -X, -Y, {0, 3, 4})));  // coplanar, opposite quadrant
  // coplanar, overlapping the first
  CHECK(meet(a, tri(O, {1, 1, 0}, {-1, 1, 0}, {0, 3, 4})));
  // coplanar, one edge along the first's edge from the corner
  CHECK(meet(a, tri(O, {0.5, 0, 0}, {0.5, -1, 0}, {0, 3, 4})));
  // through the first's interior from the shared corner
  CHECK(meet(a, tri(O, {0.5, 0.5, 1}, {0.5, 0.5, -1}, {0, 3, 4})));
  // its far edge crosses the first
  CHECK(meet(a, tri(O, {0.3, 0.3, -1}, {0.3, 0.3, 1}, {0, 3, 4})));
  // out of the plane but only the corner in common
  CHECK_FALSE(meet(a, tri(O, {1, 1, 1}, {-1, 1, 1}, {0, 3, 4})));
  // touching the first's far edge with its own edge, beyond the corner
  CHECK(meet(a, tri(O, {0.5, 0.5, 0}, {0.5, 0.5, 1}, {0, 3, 4})));
}

TEST_CASE("neighbours sharing an edge meet only when folded onto each other", "[triangle_intersection]") {
  const MeshTriangle a = tri(O, X, Y, {0, 1, 2});
  CHECK_FALSE(meet(a, tri(X, O, {0.5, -1, 0}, {1, 0, 3})));      // flat, the other side
  CHECK_FALSE(meet(a, tri(X, O, {0.5, 0.2, 1}, {1, 0, 3})));     // a hinge
  CHECK_FALSE(meet(a, tri(X, O, {0.5, 0.2, -1e-9}, {1, 0, 3})));  // nearly folded shut
  CHECK(meet(a, tri(X, O, {0.5, 0.2, 0}, {1, 0, 3})));           // folded flat onto it
  CHECK(meet(a, tri(X, O, {5, 7, 0}, {1, 0, 3})));               // folded, reaching past it
}

TEST_CASE("one ulp off the plane decides where a tolerance would not", "[triangle_intersection]") {
  // the plane z = x / 2 + y / 4 holds dyadic points exactly
  auto on = [](double x, double y) { return Vec3(x, y, x / 2 + y / 4); };
  const MeshTriangle a = tri(on(0, 0), on(1, 0), on(0, 1), {0, 1, 2});
  // a corner exactly on the plane, inside: touching
  const Vec3 touch = on(0.25, 0.25);
  CHECK(meet(a, tri(touch, touch + Vec3(0, 0, 1), touch + Vec3(0.1, 0, 1), {3, 4, 5})));
  // one ulp above: apart
  const Vec3 above(touch.x(), touch.y(), std::nextafter(touch.z(), 1.0));
  CHECK_FALSE(meet(a, tri(above, above + Vec3(0, 0, 1), above + Vec3(0.1, 0, 1), {3, 4, 5})));
  // a fold: the neighbour's free corner exactly in the plane is folded onto
  // it; one ulp out of it, it is a hinge
  const Vec3 fold = on(0.25, 0.5);
  CHECK(meet(a, tri(on(1, 0), on(0, 0), fold, {1, 0, 3})));
  const Vec3 hinge(fold.x(), fold.y(), std::nextafter(fold.z(), -1.0));
  CHECK_FALSE(meet(a, tri(on(1, 0), on(0, 0), hinge, {1, 0, 3})));
  // far from the origin a point of the plane rounds to just above or below
  // it (or onto it); the vertical triangle from there touches iff it is not
  // above, as the big-integer reference decides
  const Vec3 t(1000.125, -2000.5, 3000.25);
  const MeshTriangle far = tri(on(0, 0) + t, on(1, 0) + t, on(0, 1) + t, {0, 1, 2});
  for (int k = 1; k < 40; ++k) {
    const Vec3 rounded = t + on(k / 97.0, (40 - k) / 89.0);
    const bool touches =
        meet(far, tri(rounded, rounded + Vec3(0, 0, 1), rounded + Vec3(0.1, 0, 1), {3, 4, 5}));
    // the normal points up (+z): not above is orient3d >= 0
    const int side = test::orient3d_reference(far.corner[0], far.corner[1], far.corner[2], rounded);
    CHECK(touches == (side >= 0));
  }
}

namespace {

using I3 = std::array<std::int64_t, 3>;

I3 sub(const I3& a, const I3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
I3 cross(const I3& a, const I3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
std::int64_t dot(const I3& a, const I3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// closed triangles intersect iff no axis separates them strictly; the axes:
// both normals, the nine edge-edge crosses and each edge's normal in its
// plane (for coplanar pairs)
bool separating_axis_intersect(const std::array<I3, 3>& p, const std::array<I3, 3>& q) {
  const I3 np = cross(sub(p[1], p[0]), sub(p[2], p[0])), nq = cross(sub(q[1], q[0]), sub(q[2], q[0]));
  std::vector<I3> axes{np, nq};
  for (int i = 0; i < 3; ++i) {
    const I3 e = sub(p[(i + 1) % 3], p[i]), f = sub(q[(i + 1) % 3], q[i]);
    axes.push_back(cross(np, e));
    axes.push_back(cross(nq, f));
    for (int j = 0; j < 3; ++j) axes.push_back(cross(e, sub(q[(j + 1) % 3], q[j])));
  }
  for (const I3& axis : axes) {
    if (axis == I3{0, 0, 0}) continue;
    std::int64_t plo = INT64_MAX, phi = INT64_MIN, qlo = INT64_MAX, qhi = INT64_MIN;
    for (int i = 0; i < 3; ++i) {
      plo = std::min(plo, dot(axis, p[i])), phi = std::max(phi, dot(axis, p[i]));
      qlo = std::min(qlo, dot(axis, q[i])), qhi = std::max(qhi, dot(axis, q[i]));
    }
    if (phi < qlo || qhi < plo) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("random triangles on a small grid agree with an exact separating-axis test",
          "[triangle_intersection]") {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> grid(0, 3);
  int tested = 0, meeting = 0;
  for (int k = 0; k < 40000; ++k) {
    std::array<I3, 3> p, q;
    for (auto& v : p) v = {grid(rng), grid(rng), grid(rng)};
    for (auto& v : q) v = {grid(rng), grid(rng), grid(rng)};
    if (k % 4 == 0)  // half of these coplanar: q in p's plane z = const
      for (auto& v : q) v[2] = p[0][2] = p[1][2] = p[2][2];
    auto mesh_triangle = [](const std::array<I3, 3>& t, std::uint32_t first) {
      MeshTriangle m;
      for (int i = 0; i < 3; ++i) {
        m.corner[i] = Vec3(double(t[i][0]), double(t[i][1]), double(t[i][2]));
        m.id[i] = first + std::uint32_t(i);
      }
      return m;
    };
    const MeshTriangle mp = mesh_triangle(p, 0), mq = mesh_triangle(q, 3);
    const int pa = projection_axis(mp), qa = projection_axis(mq);
    if (pa < 0 || qa < 0) continue;  // collinear corners
    ++tested;
    const bool expected = separating_axis_intersect(p, q);
    meeting += expected;
    INFO("case " << k);
    REQUIRE(triangles_intersect(mp, pa, mq, qa) == expected);
  }
  CHECK(tested > 20000);
  CHECK(meeting > 2000);
  CHECK(tested - meeting > 2000);
}
