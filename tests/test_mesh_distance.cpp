// Exact mesh distance against independent references: brute force over all
// triangles with a different point-triangle formula, the exact signed
// distance of a box, and inside/outside of convex solids near their
// vertices and edges (where face normals alone give wrong signs).
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "core/error.h"
#include "core/random.h"
#include "geometry/mesh_distance.h"
#include "mesh_shapes.h"

using namespace screwdem;
using Catch::Matchers::Contains;

namespace {

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// the reference: the plane distance if the projection falls inside the
// triangle (three edge-side tests), else the nearest of the three edges
double reference_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  if (n.norm() > 0) {
    const Vec3 u = n.normalized();
    const Vec3 q = p - (p - a).dot(u) * u;
    if ((b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
        (a - c).cross(q - c).dot(n) >= 0)
      return std::abs((p - a).dot(u));
  }
  return std::min(
      {segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

double brute_force(const TriangleMesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < m.size(); ++t)
    best = std::min(best, reference_distance(p, m.corner(t, 0), m.corner(t, 1), m.corner(t, 2)));
  return best;
}

// exact signed distance of the box [lo, hi], m
double box_sdf(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 q = (p - 0.5 * (lo + hi)).cwiseAbs() - 0.5 * (hi - lo);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

// points on the surface of a convex mesh: vertices and edge midpoints
std::vector<Vec3> surface_features(const TriangleMesh& m) {
  std::vector<Vec3> points(m.vertices);
  for (std::size_t t = 0; t < m.size(); ++t)
    for (int k = 0; k < 3; ++k) points.push_back(0.5 * (m.corner(t, k) + m.corner(t, (k + 1) % 3)));
  return points;
}

// along the ray from an interior point through a surface point of a convex
// solid, a little before is inside and a little beyond is outside
void check_signs_near_features(const MeshDistance& d, const Vec3& interior, double eps) {
  int wrong = 0;
  for (const Vec3& s : surface_features(d.mesh())) {
    const Vec3 in = interior + (1 - eps) * (s - interior),
               out = interior + (1 + eps) * (s - interior);
    if (!(d.closest(in).distance < 0)) ++wrong;
    if (!(d.closest(out).distance > 0)) ++wrong;
  }
  CHECK(wrong == 0);
}

TriangleMesh random_soup(int n, std::uint64_t seed) {
  Random rng(seed);
  TriangleMesh m;
  for (int t = 0; t < n; ++t) {
    const Vec3 centre = rng.uniform(Vec3::Zero(), Vec3::Ones());
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    for (int k = 0; k < 3; ++k)
      m.vertices.push_back(centre + 0.1 * rng.uniform(-Vec3::Ones(), Vec3::Ones()));
    m.triangles.push_back({base, base + 1, base + 2});
  }
  return m;
}

}  // namespace

TEST_CASE("BVH nearest distance equals brute force over all triangles", "[mesh_distance]") {
  const TriangleMesh meshes[] = {test::icosphere(0.02, 3, Vec3(0.01, -0.02, 0.005)),
                                 test::uv_sphere(0.5, 20, 31), random_soup(400, 7),
                                 test::box_mesh(Vec3::Zero(), Vec3(1, 2, 3))};
  Random rng(42);
  for (const TriangleMesh& mesh : meshes) {
    const MeshDistance distance(mesh);
    const Aabb box = distance.bounds();
    const double size = box.size().maxCoeff();
    const Aabb around = box.grown(0.5 * size);
    int mismatches = 0, off_surface = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec3 p = rng.uniform(around.lo, around.hi);
      const MeshClosest c = distance.closest(p);
      const double reference = brute_force(mesh, p);
      if (!(std::abs(std::abs(c.distance) - reference) <= 1e-12 * reference + 1e-15 * size))
        ++mismatches;
      // the point returned lies on the triangle returned, at that distance
      const auto t = c.triangle;
      if (!(reference_distance(c.point, mesh.corner(t, 0), mesh.corner(t, 1), mesh.corner(t, 2)) <=
                1e-14 * size &&
            std::abs((p - c.point).norm() - std::abs(c.distance)) <= 1e-14 * size))
        ++off_surface;
    }
    CHECK(mismatches == 0);
    CHECK(off_surface == 0);
  }
}

TEST_CASE("distances to a box equal the exact box signed distance", "[mesh_distance]") {
  for (const auto& [lo, hi] : {std::pair{Vec3(0, 0, 0), Vec3(1, 1, 1)},
                               std::pair{Vec3(0.01, -0.02, 0), Vec3(0.05, 0, 0.003)}}) {
    const MeshDistance distance(test::box_mesh(lo, hi));
    const double size = (hi - lo).maxCoeff();
    Random rng(3);
    std::vector<Vec3> points;
    for (int i = 0; i < 20000; ++i) points.push_back(rng.uniform(lo - (hi - lo), hi + (hi - lo)));
    // and close to faces, edges and corners, from all 26 directions
    for (const Vec3& s : surface_features(distance.mesh()))
      for (double eps : {1e-9, 1e-5, 0.1})
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dz = -1; dz <= 1; ++dz) points.push_back(s + eps * size * Vec3(dx, dy, dz));
    int wrong_value = 0, wrong_sign = 0, wrong_normal = 0;
    for (const Vec3& p : points) {
      const double exact = box_sdf(p, lo, hi);
      const MeshClosest c = distance.closest(p);
      if (!(std::abs(c.distance - exact) <= 1e-14 * size)) ++wrong_value;
      if (std::abs(exact) > 1e-12 * size && (c.distance > 0) != (exact > 0)) ++wrong_sign;
      // the normal is the gradient of the field: outside, from the nearest
      // point of the box (p clamped to it); inside, the axis of the nearest face
      Vec3 g = Vec3::Zero();
      if (exact > 0) {
        g = (p - p.cwiseMax(lo).cwiseMin(hi)).normalized();
      } else {
        const Vec3 q = (p - 0.5 * (lo + hi)).cwiseAbs() - 0.5 * (hi - lo);
        int k = 0;
        q.maxCoeff(&k);
        Vec3 others = q;
        others[k] = -INFINITY;
        // (not on the medial planes, where the nearest face is not one)
        const double side = p[k] - 0.5 * (lo[k] + hi[k]);
        if (q[k] - others.maxCoeff() > 1e-9 * size && std::abs(side) > 1e-9 * size)
          g[k] = side > 0 ? 1 : -1;
      }
      if (std::abs(exact) > 1e-6 * size && g != Vec3::Zero() && (c.normal - g).norm() > 1e-9)
        ++wrong_normal;
    }
    CHECK(wrong_value == 0);
    CHECK(wrong_sign == 0);
    CHECK(wrong_normal == 0);
  }
}

TEST_CASE("signs are right just inside and outside every vertex and edge", "[mesh_distance]") {
  // the cube: right-angle corners; the UV sphere: 48 triangles at each pole
  check_signs_near_features(MeshDistance(test::box_mesh(Vec3::Zero(), Vec3::Ones())),
                            Vec3(0.3, 0.6, 0.45), 1e-9);
  check_signs_near_features(MeshDistance(test::uv_sphere(0.02, 24, 48)), Vec3::Zero(), 1e-9);
  check_signs_near_features(MeshDistance(test::icosphere(0.02, 2)), Vec3(0.001, 0, 0), 1e-9);
  check_signs_near_features(MeshDistance(test::cylinder_mesh(0.006, 0, 0.036, 48)),
                            Vec3(0.018, 0, 0), 1e-9);
}

TEST_CASE("signs inside and outside a sphere mesh", "[mesh_distance]") {
  const double radius = 1;
  const TriangleMesh sphere = test::icosphere(radius, 3);
  double r_in = radius;
  for (std::size_t t = 0; t < sphere.size(); ++t) {
    const Vec3 a = sphere.corner(t, 0), b = sphere.corner(t, 1), c = sphere.corner(t, 2);
    r_in = std::min(r_in, std::abs(a.dot((b - a).cross(c - a).normalized())));
  }
  const MeshDistance distance(sphere);
  Random rng(11);
  int inside = 0, outside = 0, wrong = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p = rng.uniform(-1.5 * Vec3::Ones(), 1.5 * Vec3::Ones());
    const double r = p.norm(), d = distance.closest(p).distance;
    if (r < r_in) ++inside, wrong += d < 0 ? 0 : 1;
    if (r > radius) ++outside, wrong += d > 0 ? 0 : 1;
    // |d| is bounded by the two spheres
    if (r < r_in && !(-d >= r_in - r - 1e-15 && -d <= radius - r + 1e-15)) ++wrong;
  }
  CHECK(inside > 1000);
  CHECK(outside > 1000);
  CHECK(wrong == 0);
}

TEST_CASE("an unwelded triangle soup gets the same signs as the welded mesh", "[mesh_distance]") {
  const TriangleMesh cube = test::box_mesh(Vec3::Zero(), Vec3::Ones());
  TriangleMesh soup;
  for (std::size_t t = 0; t < cube.size(); ++t) {
    const auto base = static_cast<std::uint32_t>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(cube.corner(t, k));
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  check_signs_near_features(MeshDistance(soup), Vec3(0.5, 0.5, 0.5), 1e-9);
}

TEST_CASE("queries from many threads agree with one thread", "[mesh_distance]") {
  const MeshDistance distance(test::icosphere(1, 4));
  Random rng(5);
  std::vector<Vec3> points(20000);
  for (auto& p : points) p = rng.uniform(-2 * Vec3::Ones(), 2 * Vec3::Ones());
  std::vector<double> serial(points.size()), parallel(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) serial[i] = distance.closest(points[i]).distance;
#pragma omp parallel for num_threads(4)
  for (std::size_t i = 0; i < points.size(); ++i)
    parallel[i] = distance.closest(points[i]).distance;
  CHECK(serial == parallel);
}

TEST_CASE("bad meshes and query points throw instead of giving NaN", "[mesh_distance]") {
  CHECK_THROWS_WITH(MeshDistance(TriangleMesh{}), Contains("no triangles"));
  TriangleMesh bad = test::box_mesh(Vec3::Zero(), Vec3::Ones());
  bad.triangles[3][1] = 8;
  CHECK_THROWS_WITH(MeshDistance(bad), Contains("triangle 3 refers to vertex 8"));
  bad = test::box_mesh(Vec3::Zero(), Vec3::Ones());
  bad.vertices[5].z() = INFINITY;
  CHECK_THROWS_WITH(MeshDistance(bad), Contains("vertex 5"));
  const MeshDistance distance(test::box_mesh(Vec3::Zero(), Vec3::Ones()));
  CHECK_THROWS_AS(distance.closest(Vec3(NAN, 0, 0)), Error);

  // degenerate triangles (a needle and a point) give finite answers
  TriangleMesh needles;
  needles.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(5, 5, 5)};
  needles.triangles = {{0, 1, 2}, {3, 3, 3}};
  const MeshDistance d(needles);
  CHECK(std::abs(d.closest(Vec3(1.5, 1, 0)).distance) == Approx(1.0));
  CHECK(std::abs(d.closest(Vec3(5, 5, 6)).distance) == Approx(1.0));
  CHECK(std::abs(d.closest(Vec3(-3, 4, 0)).distance) == Approx(5.0));
}

TEST_CASE("MeshDistance speed on a 50k-triangle sphere", "[.][benchmark]") {
  const TriangleMesh sphere = test::uv_sphere(0.02, 160, 160);  // 50,880 triangles
  auto start = std::chrono::steady_clock::now();
  const MeshDistance distance(sphere);
  const double build =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("MeshDistance: %zu triangles, build %.3f s\n", sphere.size(), build);
  Random rng(1);
  for (const double band : {0.002, 0.02}) {
    // points within `band` (m) of the sphere of 0.02 m, in random order and
    // then sorted into 2 mm cells (the order a grid of voxels would ask in)
    std::vector<Vec3> points(1000000);
    for (auto& p : points) {
      Vec3 dir;
      do dir = rng.uniform(-Vec3::Ones(), Vec3::Ones());
      while (dir.norm() > 1 || dir.norm() < 1e-3);
      p = (0.02 + rng.uniform(-band, band)) * dir.normalized();
    }
    for (const bool sorted : {false, true}) {
      if (sorted)
        std::sort(points.begin(), points.end(), [](const Vec3& a, const Vec3& b) {
          const auto cell = [](const Vec3& v) {
            return std::tuple(std::floor(v.z() / 0.002), std::floor(v.y() / 0.002), v.x());
          };
          return cell(a) < cell(b);
        });
      start = std::chrono::steady_clock::now();
      double sum = 0;
      for (const auto& p : points) sum += distance.closest(p).distance;
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf("  band %.3f m, %s order: %.0f queries/s on one thread (checksum %.6g)\n", band,
                  sorted ? "grid" : "random", static_cast<double>(points.size()) / s, sum);
    }
  }
  SUCCEED();
}
