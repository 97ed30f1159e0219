// The exact-position weld: same bits merge (and -0 with +0), one ulp apart
// do not; triangles keep their order and corners.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/error.h"
#include "geometry/mesh_weld.h"

using namespace screwdem;

TEST_CASE("vertices at exactly the same position are merged, nothing else", "[mesh_weld]") {
  TriangleMesh soup;
  const double x = 0.1;
  soup.vertices = {Vec3(0, 0, 0),
                   Vec3(x, 0, 0),
                   Vec3(0, x, 0),
                   Vec3(x, 0, 0),
                   Vec3(-0.0, 0, 0),
                   Vec3(0, x, 0),
                   Vec3(std::nextafter(x, 1.0), 0, 0)};
  soup.triangles = {{0, 1, 2}, {3, 5, 4}, {6, 2, 0}};
  std::size_t distinct = 0;
  const auto ids = position_ids(soup.vertices, distinct);
  CHECK(distinct == 4);
  CHECK(ids == std::vector<std::uint32_t>{0, 1, 2, 1, 0, 2, 3});

  const TriangleMesh welded = weld_exact(soup);
  REQUIRE(welded.vertices.size() == 4);
  CHECK(welded.vertices[1] == Vec3(x, 0, 0));
  CHECK(welded.vertices[3].x() > x);  // one ulp away stays apart
  CHECK(welded.triangles ==
        std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {1, 2, 0}, {3, 2, 0}});
}

TEST_CASE("welding a triangle that points past the vertex list throws", "[mesh_weld]") {
  TriangleMesh bad;
  bad.vertices = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()};
  bad.triangles = {{0, 1, 3}};
  CHECK_THROWS_AS(weld_exact(bad), Error);
  CHECK_THROWS_WITH(weld_exact(bad), Catch::Matchers::Contains("triangle 0 refers to vertex 3"));
}
