// Open surface walls: a sphere held on either side at the Hertz static
// overlap of the sheet's thickness, a front-only wall passed from behind,
// boundary loops told apart (holes, rims, tube ends), and every refusal.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "dem/simulation.h"
#include "geometry/surface_check.h"
#include "geometry/surface_shape.h"
#include "io/mesh_io.h"
#include "support.h"

using namespace screwdem;
using test::TestEffects;

namespace {

constexpr double kR = 0.002, kG = 9.81;
const double kMass = 2500 * 4.0 / 3.0 * M_PI * kR * kR * kR;
const double kEstar = 1e8 / (2 * (1 - 0.09));

double static_overlap() {
  return test::hertz_static_overlap(kMass * kG, kEstar, kR);
}

// a square sheet in z = 0 of n x n quads over [-h, h]^2, facing +z (or -z),
// without the quads listed in `missing` (index i * n + j)
TriangleMesh sheet(int n, double h, bool up = true, std::vector<int> missing = {}) {
  TriangleMesh m;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) m.vertices.emplace_back(-h + 2 * h * i / n, -h + 2 * h * j / n, 0);
  const auto at = [n](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (std::find(missing.begin(), missing.end(), i * n + j) != missing.end()) continue;
      std::array<std::uint32_t, 3> t1{at(i, j), at(i + 1, j), at(i + 1, j + 1)};
      std::array<std::uint32_t, 3> t2{at(i, j), at(i + 1, j + 1), at(i, j + 1)};
      if (!up) std::swap(t1[1], t1[2]), std::swap(t2[1], t2[2]);
      m.triangles.push_back(t1);
      m.triangles.push_back(t2);
    }
  return m;
}

std::string written(const TriangleMesh& m, const std::string& name) {
  const std::string dir = std::string(SCREWDEM_BINARY_DIR) + "/test-surface";
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name;
  write_mesh(m, path, MeshFormat::stl_binary);
  return path;
}

// a scene with one surface wall read from `file` and gravity
std::string surface_scene(const std::string& file, double thickness, const std::string& sides,
                          const std::string& extra = "") {
  return "[domain]\nmin = [-0.1, -0.1, -0.1]\nmax = [0.1, 0.1, 0.1]\n"
         "[[walls]]\nname = \"sheet\"\nmaterial = \"glass\"\nshape = \"surface\"\nfile = \"" +
         file + "\"\nthickness = " + std::to_string(thickness) + "\nsides = \"" + sides + "\"\n" +
         extra;
}

// a sphere dropped from `height` (m) above the sheet's mid-plane, after `time` s
Vec3 dropped(const std::string& file, double thickness, const std::string& sides, double height,
             double time) {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(fx, surface_scene(file, thickness, sides));
  Simulation sim(scene, 1);
  sim.add_particle(0, Vec3(0.001, 0.0013, height), Vec3::Zero());
  sim.refresh();
  sim.run_until(time);
  return sim.state().particles.position[0];
}

std::string refusal(const std::string& scene_extra) {
  try {
    test::make_scene(TestEffects{}, scene_extra);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("an open sheet holds a sphere on either side at the Hertz overlap of its thickness",
          "[surface]") {
  const double t = 0.001;
  const std::string up = written(sheet(4, 0.02, true), "sheet-up.stl");
  const std::string down = written(sheet(4, 0.02, false), "sheet-down.stl");
  // from above onto the front, and onto the back of the flipped sheet
  for (const std::string& file : {up, down}) {
    INFO(file);
    const Vec3 rest = dropped(file, t, "both", t / 2 + kR + 0.0005, 0.08);
    CHECK(t / 2 + kR - rest.z() == Approx(static_overlap()).epsilon(0.01));
  }
  // no thickness: the sheet is its mid-plane, as LIGGGHTS's fix mesh/surface
  CHECK(kR - dropped(up, 0.0, "both", kR + 0.0005, 0.08).z() ==
        Approx(static_overlap()).epsilon(0.01));
}

TEST_CASE("a front-only sheet holds a sphere on its front and lets one through from behind",
          "[surface]") {
  const double t = 0.001;
  const std::string up = written(sheet(4, 0.02, true), "front-up.stl");
  const std::string down = written(sheet(4, 0.02, false), "front-down.stl");
  const Vec3 held = dropped(up, t, "front", t / 2 + kR + 0.0005, 0.08);
  CHECK(t / 2 + kR - held.z() == Approx(static_overlap()).epsilon(0.01));
  // the flipped sheet faces down: the sphere falls onto its back and through,
  // pushed on out of the front once its centre has crossed (a one-way wall)
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(fx, surface_scene(down, t, "front"));
  Simulation sim(scene, 1);
  sim.add_particle(0, Vec3(0.001, 0.0013, t / 2 + kR + 0.0005), Vec3::Zero());
  sim.refresh();
  double lowest = 1, rising = 0;
  while (sim.state().time < 0.05 && sim.state().particles.size() == 1) {
    sim.step();
    if (sim.state().particles.size() == 1) {
      lowest = std::min(lowest, sim.state().particles.position[0].z());
      rising = std::max(rising, sim.state().particles.velocity[0].z());
    }
  }
  CHECK(lowest < -t / 2 - kR);  // wholly through
  CHECK(rising == 0.0);         // never held or thrown back up
}

TEST_CASE("a surface wall's distance is exact and its free travel never skips a contact",
          "[surface]") {
  const SurfaceShape both(sheet(4, 0.02), 0.002, SurfaceSides::both);
  const SurfaceShape front(sheet(4, 0.02), 0.002, SurfaceSides::front);
  SurfaceSample s;
  // over the face, beyond the rim (distance to the edge), behind
  REQUIRE(both.sample(Vec3(0.003, 0.004, 0.0025), 0.01, s));
  CHECK(s.distance == Approx(0.0015).margin(1e-15));
  CHECK(s.normal.z() == Approx(1.0));
  REQUIRE(both.sample(Vec3(0.023, 0.0, -0.004), 0.01, s));
  CHECK(s.distance == Approx(0.005 - 0.001).margin(1e-15));
  REQUIRE(both.sample(Vec3(0.0, 0.0, -0.0025), 0.01, s));
  CHECK(s.normal.z() == Approx(-1.0));
  CHECK_FALSE(front.sample(Vec3(0.0, 0.0, -0.0025), 0.01, s));
  CHECK(front.sample(Vec3(0.0, 0.0, 0.0025), 0.01, s));
  // a miss says how far the point may move: at that distance it still misses
  double travel = 0;
  CHECK_FALSE(both.sample_or_free_travel(Vec3(0, 0, 0.0045), 0.002, s, travel));
  CHECK(travel == Approx(0.0045 - 0.001 - 0.002).margin(1e-12));
  CHECK_FALSE(both.sample(Vec3(0, 0, 0.0045 - 0.999 * travel), 0.002, s));
  CHECK(both.sample(Vec3(0, 0, 0.0045 - 1.001 * travel), 0.002, s));
  // beyond the look-ahead (one reach past the reach) it says that much
  CHECK_FALSE(both.sample_or_free_travel(Vec3(0, 0, 0.009), 0.002, s, travel));
  CHECK(travel == Approx(0.002).margin(1e-12));
  // behind a front wall: the way to the mesh
  CHECK_FALSE(front.sample_or_free_travel(Vec3(0, 0, -0.0045), 0.002, s, travel));
  CHECK(travel == Approx(0.0045).margin(1e-12));
  CHECK_THROWS_WITH(SurfaceShape(sheet(2, 0.01), -0.001, SurfaceSides::both),
                    Catch::Contains("expected a finite thickness >= 0"));
}

TEST_CASE("boundary loops tell a hole from a sheet's outline, a box's rim and a tube's end",
          "[surface]") {
  // a flat sheet's outline: the surface lies inside it
  std::vector<BoundaryLoop> loops = boundary_loops(sheet(4, 0.02));
  REQUIRE(loops.size() == 1);
  CHECK(loops[0].outward < -0.8);  // -1 on the sides, less at the corners
  CHECK_FALSE(loops[0].one_sided);
  CHECK_FALSE(loops[0].hole);
  // a missing quad in the middle: a hole 10 mm wide, surrounded
  loops = boundary_loops(sheet(4, 0.02, true, {5}));
  REQUIRE(loops.size() == 2);
  const BoundaryLoop& hole = loops[0].hole ? loops[0] : loops[1];
  CHECK(hole.hole);
  CHECK(hole.outward == Approx(1.0).margin(0.01));
  CHECK(hole.width == Approx(0.01).margin(1e-9));
  // an open tube (24 sides): each end's surface leaves at right angles
  TriangleMesh tube;
  for (int k = 0; k < 24; ++k)
    for (double x : {0.0, 0.05})
      tube.vertices.emplace_back(x, 0.01 * std::cos(2 * M_PI * k / 24),
                                 0.01 * std::sin(2 * M_PI * k / 24));
  for (std::uint32_t k = 0; k < 24; ++k) {
    const std::uint32_t a = 2 * k, b = 2 * k + 1, c = 2 * ((k + 1) % 24) + 1, d = 2 * ((k + 1) % 24);
    tube.triangles.push_back({a, b, c});
    tube.triangles.push_back({a, c, d});
  }
  loops = boundary_loops(tube);
  REQUIRE(loops.size() == 2);
  for (const BoundaryLoop& l : loops) {
    CHECK(l.one_sided);
    CHECK_FALSE(l.hole);
  }
}

TEST_CASE("a surface with a hole wider than a particle is refused unless named an opening",
          "[surface]") {
  const std::string holed = written(sheet(4, 0.02, true, {5}), "holed.stl");  // 10 mm hole
  const std::string message = refusal(surface_scene(holed, 0.001, "both"));
  CHECK_THAT(message, Catch::Contains("test.toml") && Catch::Contains("walls[0].file") &&
                          Catch::Contains("1 hole wider than a particle (0.004 m)") &&
                          Catch::Contains("0.01 m wide"));
  // named as an opening it is meant: accepted
  CHECK(refusal(surface_scene(holed, 0.001, "both", "openings = [-0.005, -0.005, 0.0]\n")).empty());
  // a hole narrower than a particle: harmless (a 40 mm sheet of 16 quads, one missing)
  const std::string small = written(sheet(16, 0.02, true, {100}), "small-hole.stl");  // 2.5 mm
  CHECK(refusal(surface_scene(small, 0.001, "both")).empty());
}

TEST_CASE("a surface with a degenerate triangle is refused naming it", "[surface]") {
  TriangleMesh m = sheet(2, 0.01);
  m.vertices.emplace_back(0.005, 0.005, 0.001);
  m.triangles.push_back({0, 4, 8});  // three corners on the diagonal: no area
  const std::string message = refusal(surface_scene(written(m, "degenerate.stl"), 0.0, "both"));
  CHECK_THAT(message, Catch::Contains("degenerate.stl") &&
                          Catch::Contains("the mesh cannot become a surface wall") &&
                          Catch::Contains("1 degenerate triangle (zero area or a repeated vertex)") &&
                          Catch::Contains("8"));  // the triangle added last, index 8
}

TEST_CASE("a front-only surface whose triangles disagree on orientation is refused", "[surface]") {
  TriangleMesh m = sheet(2, 0.01);
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  const std::string file = written(m, "flipped.stl");
  CHECK_THAT(refusal(surface_scene(file, 0.0, "front")),
             Catch::Contains("disagree on orientation") &&
                 Catch::Contains("a wall met from its front only needs one orientation"));
  CHECK(refusal(surface_scene(file, 0.0, "both")).empty());  // both sides: orientation is moot
}

TEST_CASE("a surface wall's thickness and sides keys are checked", "[surface]") {
  const std::string file = written(sheet(2, 0.01), "keys.stl");
  CHECK_THAT(refusal(surface_scene(file, -0.001, "both")),
             Catch::Contains("walls[0].thickness"));
  CHECK_THAT(refusal(surface_scene(file, 0.001, "back")), Catch::Contains("walls[0].sides"));
  CHECK_THAT(refusal(surface_scene(file, 0.001, "both", "openings = [0.0, 0.0]\n")),
             Catch::Contains("three numbers each"));
}
