// Mesh validation against closed forms: a unit cube (exact volume and area),
// an icosphere (between its inscribed ball and its circumsphere), and cubes
// broken on purpose, one problem at a time; overlapping shells, also through
// `screwdem screw info`.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include "geometry/mesh_check.h"
#include "io/mesh_io.h"
#include "mesh_shapes.h"

using namespace screwdem;
using Catch::Matchers::Contains;

namespace {

const TriangleMesh kCube = test::box_mesh(Vec3::Zero(), Vec3::Ones());

// one line of the report that contains `word`, or "" if none does
std::string problem_with(const MeshReport& r, const std::string& word) {
  for (const auto& p : r.problems)
    if (p.find(word) != std::string::npos) return p;
  return "";
}

}  // namespace

TEST_CASE("a unit cube is closed and outward, volume 1 and area 6", "[mesh_check]") {
  const MeshReport r = check_mesh(kCube);
  INFO((r.problems.empty() ? "" : r.problems.front()));
  CHECK(r.ok());
  CHECK(r.triangles == 12);
  CHECK(r.vertices == 8);
  CHECK(r.boundary_edges == 0);
  CHECK(r.non_manifold_edges == 0);
  CHECK(r.inconsistent_edges == 0);
  CHECK(r.degenerate_triangles == 0);
  CHECK(r.duplicate_triangles == 0);
  CHECK_FALSE(r.inward);
  CHECK(r.volume == Approx(1.0).epsilon(1e-15));
  CHECK(r.area == Approx(6.0).epsilon(1e-15));
  CHECK(r.bounds.lo == Vec3::Zero());
  CHECK(r.bounds.hi == Vec3::Ones());
}

TEST_CASE("a box far from the origin keeps its volume to round-off", "[mesh_check]") {
  // a 10 mm box 1 km away: the volume is taken about the box centre
  const Vec3 lo(1000, -1000, 500);
  const MeshReport r = check_mesh(test::box_mesh(lo, lo + Vec3(0.01, 0.02, 0.03)));
  CHECK(r.ok());
  CHECK(r.volume == Approx(6e-6).epsilon(1e-6));
  CHECK(r.area == Approx(2 * (2e-4 + 3e-4 + 6e-4)).epsilon(1e-6));
}

TEST_CASE("an icosphere lies between its inscribed ball and its circumsphere", "[mesh_check]") {
  const double radius = 0.02;  // m
  const TriangleMesh sphere = test::icosphere(radius, 3);
  const MeshReport r = check_mesh(sphere);
  CHECK(r.ok());
  CHECK(r.triangles == 1280);

  // a convex polyhedron inscribed in the sphere contains the ball of its
  // smallest face distance, and is contained by the sphere
  double r_in = radius;
  for (std::size_t t = 0; t < sphere.size(); ++t) {
    const Vec3 a = sphere.corner(t, 0), b = sphere.corner(t, 1), c = sphere.corner(t, 2);
    r_in = std::min(r_in, std::abs(a.dot((b - a).cross(c - a).normalized())));
  }
  const double pi = std::numbers::pi;
  CHECK(r.volume < 4.0 / 3.0 * pi * radius * radius * radius);
  CHECK(r.volume > 4.0 / 3.0 * pi * r_in * r_in * r_in);
  CHECK(r.area < 4 * pi * radius * radius);
  CHECK(r.area > 4 * pi * r_in * r_in);
  // and at this refinement both are within 1 % of the sphere
  CHECK(r.volume == Approx(4.0 / 3.0 * pi * std::pow(radius, 3)).epsilon(0.01));
}

TEST_CASE("a UV sphere and a cylinder are closed and outward", "[mesh_check]") {
  CHECK(check_mesh(test::uv_sphere(1.0, 12, 16)).ok());
  const MeshReport c = check_mesh(test::cylinder_mesh(0.006, 0, 0.036, 64));
  CHECK(c.ok());
  // a regular 64-gon prism: area of the polygon times length
  const double polygon = 0.5 * 64 * 0.006 * 0.006 * std::sin(2 * std::numbers::pi / 64);
  CHECK(c.volume == Approx(polygon * 0.036).epsilon(1e-12));
}

TEST_CASE("a cube with one triangle removed has boundary edges, located", "[mesh_check]") {
  TriangleMesh m = kCube;
  m.triangles.erase(m.triangles.begin() + 4);  // on the -y face: corners 0, 1, 5
  const MeshReport r = check_mesh(m);
  CHECK_FALSE(r.ok());
  CHECK(r.boundary_edges == 3);
  const std::string line = problem_with(r, "boundary");
  INFO(line);
  CHECK_THAT(line, Contains("3 boundary edges (not watertight), first at ("));
  // the first boundary edge is one of the hole's: between two of its corners
  int corners_named = 0;
  for (const char* corner : {"(0, 0, 0) m", "(1, 0, 0) m", "(1, 0, 1) m"})
    if (line.find(corner) != std::string::npos) ++corners_named;
  CHECK(corners_named == 2);
  CHECK_FALSE(r.inward);  // an open mesh is not called inside out
}

TEST_CASE("a flipped triangle makes its three edges inconsistent", "[mesh_check]") {
  TriangleMesh m = kCube;
  std::swap(m.triangles[7][1], m.triangles[7][2]);
  const MeshReport r = check_mesh(m);
  CHECK(r.boundary_edges == 0);
  CHECK(r.inconsistent_edges == 3);
  CHECK_THAT(problem_with(r, "orientation"),
             Contains("3 edges where neighbouring triangles disagree on orientation, first "
                      "between triangles"));
  CHECK_FALSE(r.inward);
}

TEST_CASE("a fully flipped cube is reported inside out", "[mesh_check]") {
  TriangleMesh m = kCube;
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  const MeshReport r = check_mesh(m);
  CHECK(r.inward);
  CHECK(r.inconsistent_edges == 0);
  CHECK(r.volume == Approx(-1.0));
  CHECK_THAT(problem_with(r, "inside out"), Contains("signed volume is -1 m^3"));
}

TEST_CASE("duplicate triangles are found, in either orientation", "[mesh_check]") {
  TriangleMesh m = kCube;
  m.triangles.push_back(m.triangles[3]);
  m.triangles.push_back({m.triangles[5][0], m.triangles[5][2], m.triangles[5][1]});
  const MeshReport r = check_mesh(m);
  CHECK(r.duplicate_triangles == 2);
  CHECK_THAT(problem_with(r, "duplicate"),
             Contains("2 duplicate triangles (the same three vertices as another), first "
                      "triangle 12 repeats triangle 3"));
  CHECK(r.non_manifold_edges > 0);  // the copies share edges with two others
}

TEST_CASE("degenerate triangles: a repeated vertex and zero area", "[mesh_check]") {
  TriangleMesh m = kCube;
  m.vertices.emplace_back(0.5, 0, 0);  // 8: on the edge 0 - 1
  m.triangles.push_back({0, 0, 1});    // 12: repeated vertex
  m.triangles.push_back({0, 8, 1});    // 13: collinear
  m.vertices.emplace_back(1, 1, 1);    // 9: a second copy of vertex 7
  m.triangles.push_back({7, 9, 3});    // 14: repeated position
  const MeshReport r = check_mesh(m);
  CHECK(r.degenerate_triangles == 3);
  CHECK_THAT(problem_with(r, "degenerate"),
             Contains("3 degenerate triangles (zero area or a repeated vertex), first triangle 12 "
                      "at (0, 0, 0) m"));
}

TEST_CASE("an edge shared by three triangles is non-manifold", "[mesh_check]") {
  TriangleMesh m = kCube;
  m.vertices.emplace_back(0.5, 0.5, 2);  // a fin on the edge 4 - 5 (top face)
  m.triangles.push_back({4, 5, 8});
  const MeshReport r = check_mesh(m);
  CHECK(r.non_manifold_edges == 1);
  CHECK(r.boundary_edges == 2);
  CHECK_THAT(problem_with(r, "non-manifold"),
             Contains("1 non-manifold edge (used by more than two triangles), first at (0, 0, 1) m "
                      "- (1, 0, 1) m (3 triangles"));
}

TEST_CASE("an unwelded cube (a triangle soup) is judged by positions", "[mesh_check]") {
  TriangleMesh soup;
  for (std::size_t t = 0; t < kCube.size(); ++t) {
    const auto base = static_cast<std::uint32_t>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(kCube.corner(t, k));
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  const MeshReport r = check_mesh(soup);
  CHECK(r.ok());
  CHECK(r.vertices == 36);
}

TEST_CASE("bad indices and non-finite vertices are reported, not crashed on", "[mesh_check]") {
  TriangleMesh m = kCube;
  m.triangles.push_back({0, 1, 99});
  m.vertices[2].x() = std::nan("");
  const MeshReport r = check_mesh(m);
  CHECK(r.non_finite_vertices == 1);
  CHECK(r.invalid_triangles == 5);  // four triangles on vertex 2, and the one past the list
  CHECK_THAT(problem_with(r, "not finite"),
             Contains("1 vertex is not finite, first vertex 2 (nan, 1, 0) m"));
  CHECK_THAT(problem_with(r, "missing"), Contains("first triangle 1 (vertex 2 is not finite)"));
  CHECK(std::isfinite(r.volume));
  CHECK_THAT(check_mesh(TriangleMesh{}).problems.front(), Contains("no triangles"));
}

TEST_CASE("a closed shaft surrounds its axis, a cube beside the axis does not", "[mesh_check]") {
  const TriangleMesh shaft = test::cylinder_mesh(0.006, 0, 0.036, 32);  // the study's shaft
  CHECK(check_encloses_axis(shaft, Vec3::Zero(), Vec3::UnitX()) == "");
  CHECK(check_encloses_axis(shaft, Vec3(0, 0.001, -0.002), Vec3(-2, 0, 0)) == "");

  const TriangleMesh beside = test::box_mesh(Vec3(0, 0.01, 0.01), Vec3(0.036, 0.02, 0.02));
  const std::string why = check_encloses_axis(beside, Vec3::Zero(), Vec3::UnitX());
  INFO(why);
  CHECK_THAT(why, Contains("does not surround the axis through (0, 0, 0) m along (1, 0, 0)"));
  CHECK_THAT(why, Contains("41 of 41 points"));
  CHECK_THAT(why, Contains("first at ("));

  // a shaft with a gap: two cylinders end to end with room between them
  TriangleMesh gap = test::cylinder_mesh(0.006, 0, 0.015, 32);
  const TriangleMesh second = test::cylinder_mesh(0.006, 0.021, 0.036, 32);
  const auto base = static_cast<std::uint32_t>(gap.vertices.size());
  gap.vertices.insert(gap.vertices.end(), second.vertices.begin(), second.vertices.end());
  for (auto t : second.triangles) gap.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const std::string gap_why = check_encloses_axis(gap, Vec3::Zero(), Vec3::UnitX());
  INFO(gap_why);
  CHECK_THAT(gap_why, Contains("7 of 41 points"));  // 6 mm of 36 mm: 41 * 6 / 36 = 6.8
  CHECK_THAT(gap_why, Contains("first at (0.0153659"));

  CHECK_THAT(check_encloses_axis(shaft, Vec3::Zero(), Vec3::Zero()), Contains("not a valid axis"));
}

namespace {

TriangleMesh two_cubes(const Vec3& shift) {
  TriangleMesh m = test::box_mesh(Vec3::Zero(), Vec3::Constant(0.01));
  const TriangleMesh b = test::box_mesh(shift, shift + Vec3::Constant(0.01));
  for (auto t : b.triangles) m.triangles.push_back({t[0] + 8, t[1] + 8, t[2] + 8});
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  return m;
}

}  // namespace

TEST_CASE("overlapping shells are reported with their first intersecting pair", "[mesh_check]") {
  // two closed, outward 10 mm cubes, the second 5 mm along each axis: every
  // edge is fine, and the integral counts 2000 mm^3 for a union of 1875
  const MeshReport r = check_mesh(two_cubes(Vec3::Constant(0.005)));
  CHECK(r.boundary_edges == 0);
  CHECK(r.inconsistent_edges == 0);
  CHECK(r.volume == Approx(2e-6));
  CHECK_FALSE(r.ok());
  CHECK(r.intersecting_pairs > 0);
  const std::string line = problem_with(r, "intersecting");
  INFO(line);
  CHECK_THAT(line, Contains("pairs of intersecting triangles (the surface passes through itself, "
                            "so it bounds no solid and the volume is not one), first triangle "));
  // the first pair is a triangle of the first cube and one of the second,
  // each with its corners
  CHECK_THAT(line, Contains(" and triangle 1"));
  CHECK_THAT(line, Contains(" m, ("));
  // apart, the two shells are a clean mesh (of two solids)
  CHECK(check_mesh(two_cubes(Vec3(0.02, 0, 0))).ok());
}

namespace {

struct Cli {
  int status;
  std::string output;
};

// `screwdem screw info` on a mesh written to the test folder
Cli screw_info(const TriangleMesh& mesh, const std::string& name, const std::string& options = "") {
  const std::filesystem::path dir =
      std::filesystem::path(SCREWDEM_BINARY_DIR) / "test-output" / "mesh_check";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / name).string(), log = (dir / (name + ".log")).string();
  write_mesh(mesh, file, mesh_format_for(file));
  std::string command = SCREWDEM_CLI;
  command += " screw info '" + file + "' " + options + " > '" + log + "' 2>&1";
  const int rc = std::system(command.c_str());
  std::ifstream in(log);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1,
          std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>())};
}

}  // namespace

TEST_CASE("screw info says PROBLEMS for overlapping shells and exits 1 with no volume",
          "[mesh_check]") {
  for (const char* options : {"", "--check"}) {
    INFO("options '" << options << "'");
    const Cli bad = screw_info(two_cubes(Vec3::Constant(0.005)), "two-cubes.stl", options);
    INFO(bad.output);
    CHECK(bad.status == 1);
    CHECK_THAT(bad.output, Contains("self-intersection: YES"));
    CHECK_THAT(bad.output, Contains("problem: "));
    CHECK_THAT(bad.output, Contains("pairs of intersecting triangles"));
    CHECK_THAT(bad.output, Contains("volume: NONE, the surface bounds no solid"));
    CHECK_THAT(bad.output, Contains("status: PROBLEMS"));
  }
  const Cli good = screw_info(kCube, "cube.stl");
  INFO(good.output);
  CHECK(good.status == 0);
  CHECK_THAT(good.output, Contains("self-intersection: none"));
  CHECK_THAT(good.output, Contains("volume 1 m^3"));
  CHECK_THAT(good.output, Contains("status: ok"));
}
