// Self-intersection of whole meshes: overlapping shells and a folded mesh
// are found with their first pair; closed, clean meshes (a cube, spheres,
// every shipped screw design as generated) have none; the hierarchy finds
// exactly the pairs that testing every pair finds on random meshes.
#include <catch2/catch.hpp>
#include <chrono>
#include <random>

#include "geometry/self_intersection.h"
#include "io/builtin_designs.h"
#include "mesh_shapes.h"
#include "screws/blade_mesh.h"

using namespace screwdem;

namespace {

// two meshes as one triangle list, the second's vertices after the first's
TriangleMesh joined(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const auto base = static_cast<std::uint32_t>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

void check_against_all_pairs(const TriangleMesh& m) {
  const SelfIntersections fast = find_self_intersections(m);
  const SelfIntersections all = find_self_intersections_all_pairs(m);
  CHECK(fast.pairs == all.pairs);
  if (all.pairs > 0) {
    CHECK(fast.first == all.first);
    CHECK(fast.second == all.second);
  }
}

}  // namespace

TEST_CASE("closed clean meshes do not intersect themselves", "[self_intersection]") {
  CHECK(find_self_intersections(test::box_mesh(Vec3::Zero(), Vec3::Ones())).pairs == 0);
  CHECK(find_self_intersections(test::icosphere(0.02, 3)).pairs == 0);
  CHECK(find_self_intersections(test::uv_sphere(1.0, 12, 16)).pairs == 0);
  CHECK(find_self_intersections(test::cylinder_mesh(0.006, 0, 0.036, 64)).pairs == 0);
  // two cubes side by side, apart
  CHECK(find_self_intersections(joined(test::box_mesh(Vec3::Zero(), Vec3::Ones()),
                                       test::box_mesh(Vec3(1.5, 0, 0), Vec3(2.5, 1, 1))))
            .pairs == 0);
}

TEST_CASE("two overlapping cubes intersect with the first pair by index", "[self_intersection]") {
  // 10 mm cubes, the second moved by 5 mm along every axis
  const TriangleMesh m = joined(test::box_mesh(Vec3::Zero(), Vec3::Constant(0.01)),
                                test::box_mesh(Vec3::Constant(0.005), Vec3::Constant(0.015)));
  const SelfIntersections s = find_self_intersections(m);
  CHECK(s.pairs > 0);
  // the first cube's triangles are 0-11, the second's 12-23: only pairs
  // across the two can meet
  CHECK(s.first < 12);
  CHECK(s.second >= 12);
  check_against_all_pairs(m);
  // cubes that touch along a face meet too (coplanar overlap)
  CHECK(find_self_intersections(joined(test::box_mesh(Vec3::Zero(), Vec3::Ones()),
                                       test::box_mesh(Vec3(1, 0.2, 0.2), Vec3(2, 0.8, 0.8))))
            .pairs > 0);
}

TEST_CASE("a folded cube with one corner pushed through the opposite face is found", "[self_intersection]") {
  // every edge still has two triangles that agree on orientation: only the
  // self-intersection test sees the fold
  TriangleMesh m = test::box_mesh(Vec3::Zero(), Vec3::Ones());
  m.vertices[7] = Vec3(0.4, 0.6, -0.5);  // the corner (1, 1, 1), through the floor
  const SelfIntersections s = find_self_intersections(m);
  CHECK(s.pairs > 0);
  check_against_all_pairs(m);
  // a strip folded flat onto itself along a shared edge
  TriangleMesh strip;
  strip.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 0}};
  strip.triangles = {{0, 1, 2}, {1, 0, 3}};
  const SelfIntersections f = find_self_intersections(strip);
  CHECK(f.pairs == 1);
  CHECK(f.first == 0);
  CHECK(f.second == 1);
}

TEST_CASE("the shipped screw designs as generated are free of self-intersection", "[self_intersection]") {
  for (const char* name : {"A", "B", "C", "D"}) {
    INFO("design " << name);
    const ScrewMesh m = generate_screw_mesh(design_by_name_or_file(name));
    const auto t0 = std::chrono::steady_clock::now();
    const SelfIntersections s = find_self_intersections(m.mesh);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    WARN(name << ": " << m.mesh.size() << " triangles checked in " << ms << " ms");
    CHECK(m.mesh.size() > 20000);
    CHECK(s.pairs == 0);
  }
}

TEST_CASE("the hierarchy finds what testing every pair finds", "[self_intersection]") {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  for (int round = 0; round < 20; ++round) {
    INFO("round " << round);
    // 150 small triangles on a pool of 120 vertices: shared corners and edges
    // appear, and crossings among neighbours
    TriangleMesh m;
    for (int v = 0; v < 120; ++v) m.vertices.emplace_back(u(rng), u(rng), 0.3 * u(rng));
    std::uniform_int_distribution<std::uint32_t> pick(0, 119);
    for (int t = 0; t < 150; ++t) {
      const std::uint32_t a = pick(rng);
      std::uint32_t b = pick(rng), c = pick(rng);
      // keep triangles small: corners near a
      for (int tries = 0; tries < 50 && (m.vertices[b] - m.vertices[a]).norm() > 0.3; ++tries) b = pick(rng);
      for (int tries = 0; tries < 50 && (m.vertices[c] - m.vertices[a]).norm() > 0.3; ++tries) c = pick(rng);
      m.triangles.push_back({a, b, c});
    }
    check_against_all_pairs(m);
  }
  // a sphere whose vertices are jittered until it folds in places
  TriangleMesh sphere = test::icosphere(1.0, 3);
  for (Vec3& v : sphere.vertices) v += 0.3 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
  const SelfIntersections s = find_self_intersections(sphere);
  CHECK(s.pairs > 0);
  check_against_all_pairs(sphere);
}
