// Level sets as wall shapes against exact signed distances: a sphere on
// shells through the band, a meshed capped cylinder and the analytic
// SolidCylinder, the sign inside thin plates against voxel size, the reach
// of the exterior band, deep interiors, and concurrent queries.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "geometry/analytic_shapes.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "level_set_support.h"

using namespace screwdem;
using test::angle_deg;

namespace {

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

// the exact outward normal of an SDF by central differences
template <typename Sdf>
Vec3 exact_normal(const Sdf& sdf, const Vec3& p) {
  const double e = 1e-7;
  Vec3 g;
  for (int k = 0; k < 3; ++k) {
    Vec3 d = Vec3::Zero();
    d[k] = e;
    g[k] = sdf(p + d) - sdf(p - d);
  }
  return g.normalized();
}

struct Errors {
  double distance = 0;  // largest |phi - exact|, m
  double angle = 0;     // largest normal error, degrees
  int misses = 0;       // samples that returned false
  int count = 0;
  void add(double d, double a) {
    distance = std::max(distance, d);
    angle = std::max(angle, a);
    ++count;
  }
};

// a cylinder of radius 6 mm (the study's shaft), 30 mm long, about x
constexpr double kX0 = -0.015, kX1 = 0.015, kR = 0.006;

}  // namespace

TEST_CASE("a level-set sphere matches the exact sphere on shells through the band", "[level_set]") {
  // 0.1 mm voxels, band 3 mm: the study's particle radius (2 mm) plus skin
  // and overlap fits with room for the stencil
  LevelSetSettings s;
  s.voxel_size = 1e-4;
  s.exterior_band = 3e-3;
  s.interior_band = 1e-3;
  const Vec3 c(0.0012, -0.0003, 0.0007);
  const double radius = 0.008;
  const LevelSetShape shape(LevelSet::sphere(c, radius, s), "sphere");
  std::mt19937_64 rng(1);
  // measured: 0.003 voxel and 0.45 degrees at every shell up to 2.75 mm
  for (double d : {-0.8e-3, -0.3e-3, 0.0, 0.5e-3, 1e-3, 2e-3, 2.5e-3, 2.75e-3}) {
    Errors e;
    for (int k = 0; k < 4000; ++k) {
      const Vec3 n = random_direction(rng);
      SurfaceSample out;
      if (!shape.sample(c + (radius + d) * n, 2.8e-3, out)) {
        ++e.misses;
        continue;
      }
      e.add(std::abs(out.distance - d), angle_deg(out.normal, n));
    }
    INFO("shell at " << d * 1e3 << " mm: " << e.distance / s.voxel_size << " voxel, " << e.angle
                     << " degrees");
    CHECK(e.misses == 0);
    CHECK(e.distance < 0.01 * s.voxel_size);
    CHECK(e.angle < 1.0);
  }
}

TEST_CASE("a meshed capped cylinder matches its exact signed distance", "[level_set]") {
  // 0.2 mm voxels so the test builds fast; errors scale with the voxel.
  // Measured (0.1 / 0.2 mm): faces 0.003 / 0.004 voxel and 0.4 / 0.8 degrees;
  // within two voxels of the rims, where the normal turns through 90
  // degrees, 0.2 voxel and 40 degrees; on the inner medial surface (the
  // kink of the exact field) 0.3 voxel. Without the exact band OpenVDB's
  // faces were off by 0.13 voxel and 10 degrees.
  const double h = 2e-4;
  LevelSetSettings s;
  s.voxel_size = h;
  s.exterior_band = 3e-3;
  s.interior_band = 1e-3;
  const TriangleMesh mesh = test::capped_cylinder_mesh(kX0, kX1, kR, 512);
  const LevelSetShape shape(LevelSet::from_mesh(mesh, s), "cylinder");
  auto exact = [](const Vec3& p) { return test::cylinder_sdf(p, kX0, kX1, kR); };
  // the 512-gon lies inside the circle by r (1 - cos(pi / 512))
  const double facets = kR * (1 - std::cos(M_PI / 512));

  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> ux(kX0 - 3e-3, kX1 + 3e-3), ur(-kR - 3e-3, kR + 3e-3);
  Errors face, rim, medial;
  for (int k = 0; k < 60000; ++k) {
    const Vec3 p(ux(rng), ur(rng), ur(rng));
    const double d = exact(p);
    // the interior band less the stencil, the exterior band less the stencil
    if (d > 2.6e-3 || d < -0.6e-3) continue;
    const double radial = std::hypot(p.y(), p.z()) - kR;
    const double axial = std::abs(p.x()) - 0.5 * (kX1 - kX0);
    SurfaceSample out;
    if (!shape.sample(p, 2.8e-3, out)) {
      ++face.misses;
      continue;
    }
    const double err = std::abs(out.distance - d),
                 ang = angle_deg(out.normal, exact_normal(exact, p));
    if (d > 0 ? (radial > -2 * h && axial > -2 * h) : false) {
      rim.add(err, ang);
    } else if (d <= 0 && std::abs(radial - axial) < 3 * h) {
      medial.add(err, 0);
    } else {
      face.add(err, ang);
    }
  }
  INFO("faces " << face.distance / h << " voxel, " << face.angle << " deg; rims "
                << rim.distance / h << " voxel, " << rim.angle << " deg; medial "
                << medial.distance / h << " voxel");
  CHECK(face.misses == 0);
  CHECK(face.count > 10000);
  CHECK(face.distance < 0.02 * h + facets);
  CHECK(face.angle < 2.0);
  CHECK(rim.distance < 0.4 * h);
  CHECK(rim.angle < 50.0);
  CHECK(medial.distance < 0.5 * h);
}

TEST_CASE("a level-set cylinder and the analytic SolidCylinder agree", "[level_set]") {
  const double h = 2e-4;
  LevelSetSettings s;
  s.voxel_size = h;
  s.exterior_band = 3e-3;
  s.interior_band = 1e-3;
  const LevelSetShape level_set(
      LevelSet::from_mesh(test::capped_cylinder_mesh(kX0, kX1, kR, 512), s));
  const SolidCylinder analytic(Vec3(kX0, 0, 0), Vec3(kX1, 0, 0), kR);
  // particle centres 0.2 to 2.6 mm out round the side and the ends
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(kX0 - 3e-3, kX1 + 3e-3), ur(-kR - 3e-3, kR + 3e-3);
  Errors e;
  for (int k = 0; k < 40000; ++k) {
    const Vec3 p(ux(rng), ur(rng), ur(rng));
    SurfaceSample a, b;
    if (!analytic.sample(p, 2.8e-3, a) || a.distance > 2.6e-3 || a.distance < 2e-4) continue;
    REQUIRE(level_set.sample(p, 2.8e-3, b));
    // skip the two voxels around the rims, where normals fan out
    const double radial = std::hypot(p.y(), p.z()) - kR, axial = std::abs(p.x()) - kX1;
    if (radial > -2 * h && axial > -2 * h) continue;
    e.add(std::abs(a.distance - b.distance), angle_deg(a.normal, b.normal));
  }
  INFO(e.count << " points: " << e.distance / h << " voxel, " << e.angle << " degrees");
  CHECK(e.count > 5000);
  CHECK(e.distance < 0.02 * h);
  CHECK(e.angle < 2.0);
}

TEST_CASE("a 2 mm plate reads as solid inside at the recommended voxel", "[level_set]") {
  // a plate tilted against the voxel axes; the sign of every interior point
  // is checked. Measured on 1 and 2 mm plates: all signs right down to
  // thickness / voxel = 1.5; at 1.25 about 1 % wrong, at 1.0 about 18 %, at
  // 0.75 half, the mid-plane included. Recommended: voxel <= thickness / 10
  // (0.1-0.2 mm for the 2 mm blades), which also keeps distances accurate;
  // distances inside a plate err by up to half a voxel at the mid-plane,
  // where the exact field has a kink.
  const Mat3 rot = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 centre(0.0011, -0.0007, 0.0003);
  auto wrong_signs = [&](double thickness, double h) {
    const Vec3 half(0.005, 0.005, 0.5 * thickness);
    LevelSetSettings s;
    s.voxel_size = h;
    s.exterior_band = std::max(1e-3, 2 * h);
    s.interior_band = std::max(6e-4, 2 * h);
    const LevelSetShape plate(LevelSet::from_mesh(test::box_mesh(centre, half, rot), s));
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-0.004, 0.004), w(-0.45, 0.45);
    int wrong = 0;
    for (int k = 0; k < 5000; ++k) {
      const Vec3 p = centre + rot * Vec3(u(rng), u(rng), w(rng) * thickness);
      SurfaceSample out;
      wrong += !plate.sample(p, 1.0, out) || !(out.distance < 0);
    }
    return wrong;
  };
  CHECK(wrong_signs(2e-3, 1e-4) == 0);  // the recommended 0.1 mm: ratio 20
  CHECK(wrong_signs(2e-3, 5e-4) == 0);  // ratio 4
  CHECK(wrong_signs(1e-3, 5e-4) == 0);  // ratio 2
  // where it starts failing (documents the limit; not a goal)
  CHECK(wrong_signs(1e-3, 1e-3) > 0);  // ratio 1
}

TEST_CASE("the exterior band reaches a particle centre 2.5 mm from the wall", "[level_set]") {
  // R + skin + overlap = 2 + 0.4 + 0.1 mm: a band of 3 mm holds it, OpenVDB's
  // default of three voxels (0.3 mm at 0.1 mm voxels) loses the contact
  const double h = 2e-4, gap = 2.5e-3, reach = 2.6e-3;
  const TriangleMesh mesh = test::capped_cylinder_mesh(kX0, kX1, kR, 512);
  const Vec3 p(0.003, 0, kR + gap);  // off the side, normal +z
  LevelSetSettings s;
  s.voxel_size = h;
  s.exterior_band = 3e-3;
  s.interior_band = 6e-4;
  const LevelSetShape wide(LevelSet::from_mesh(mesh, s));
  CHECK(wide.reach_limit() >= reach);
  SurfaceSample out;
  REQUIRE(wide.sample(p, reach, out));
  CHECK(out.distance == Approx(gap).margin(0.01 * h));
  CHECK(angle_deg(out.normal, Vec3::UnitZ()) < 1.0);
  // a reach short of the point: false
  CHECK_FALSE(wide.sample(p, 2e-3, out));

  s.exterior_band = 3 * h;
  const LevelSetShape narrow(LevelSet::from_mesh(mesh, s));
  CHECK(narrow.reach_limit() < reach);
  CHECK_FALSE(narrow.sample(p, reach, out));
}

TEST_CASE("points deep inside read as inside, far points and NaN as out of reach", "[level_set]") {
  const double h = 2e-4;
  LevelSetSettings s;
  s.voxel_size = h;
  s.exterior_band = 1e-3;
  s.interior_band = 6e-4;
  const LevelSetShape shape(LevelSet::from_mesh(test::capped_cylinder_mesh(kX0, kX1, kR, 256), s));
  SurfaceSample out;
  // the axis is 6 mm deep, ten times the interior band: inside, depth unknown
  REQUIRE(shape.sample(Vec3(0.001, 0, 0), 1e-3, out));
  CHECK(out.distance == Approx(-s.interior_band).margin(1e-9));
  CHECK(out.normal.norm() == Approx(1.0));
  // out of the box, beyond the band inside the box, not a number
  CHECK_FALSE(shape.sample(Vec3(0.1, 0, 0), 1.0, out));
  CHECK_FALSE(shape.sample(Vec3(0, kR + 0.5e-3, kR + 0.5e-3), 1.0, out));
  CHECK_FALSE(shape.sample(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0), 1.0, out));
  // the box is the band round the surface
  const Aabb b = shape.bounds();
  CHECK(b.lo.x() == Approx(kX0 - s.exterior_band).margin(h));
  CHECK(b.hi.z() == Approx(kR + s.exterior_band).margin(h));
  CHECK(shape.describe().find("level set") != std::string::npos);
}

TEST_CASE("concurrent queries from several threads equal serial ones bit for bit", "[level_set]") {
  LevelSetSettings s;
  s.voxel_size = 2e-4;
  s.exterior_band = 1e-3;
  s.interior_band = 6e-4;
  // ten shapes queried in turn, from one thread and from four
  std::vector<std::unique_ptr<LevelSetShape>> shapes;
  for (int k = 0; k < 10; ++k)
    shapes.push_back(std::make_unique<LevelSetShape>(
        LevelSet::sphere(Vec3(0.001 * k, 0, 0), 0.004 + 0.0002 * k, s)));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.006, 0.006);
  const int n = 60000;
  std::vector<Vec3> points(n);
  for (auto& p : points) p = Vec3(0.005 + 1.5 * u(rng), u(rng), u(rng));

  auto run = [&](int threads, std::vector<SurfaceSample>& out, std::vector<char>& hit) {
    out.assign(n, SurfaceSample{});
    hit.assign(n, 0);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 97)
    for (int k = 0; k < n; ++k) {
      const auto& shape = *shapes[std::size_t(k % 10 < 3 ? k % 3 : k % 10)];
      hit[std::size_t(k)] = shape.sample(points[std::size_t(k)], 1.0, out[std::size_t(k)]);
    }
  };
  std::vector<SurfaceSample> serial, parallel;
  std::vector<char> serial_hit, parallel_hit;
  run(1, serial, serial_hit);
  run(4, parallel, parallel_hit);
  int hits = 0, mismatches = 0;
  for (int k = 0; k < n; ++k) {
    const auto i = std::size_t(k);
    hits += serial_hit[i];
    mismatches += serial_hit[i] != parallel_hit[i] || serial[i].distance != parallel[i].distance ||
                  serial[i].normal != parallel[i].normal;
  }
  CHECK(hits > n / 4);
  CHECK(mismatches == 0);
}

TEST_CASE("shapes built and dropped in turn each read their own grid", "[level_set]") {
  LevelSetSettings s;
  s.voxel_size = 2e-4;
  s.exterior_band = 1e-3;
  s.interior_band = 6e-4;
  const Vec3 p(0.0051, 0.0002, 0);
  // each sphere is built, read at the same point, and dropped, so its memory
  // is reused by the next: a lookup table must point into its own grid only
  for (int k = 0; k < 12; ++k) {
    const double radius = 0.005 + 5e-5 * k;  // p stays inside the band less the stencil
    auto shape = std::make_unique<LevelSetShape>(LevelSet::sphere(Vec3::Zero(), radius, s));
    SurfaceSample out;
    REQUIRE(shape->sample(p, 1.0, out));
    CHECK(out.distance == Approx(p.norm() - radius).margin(0.01 * s.voxel_size));
  }
}

TEST_CASE("a grid with a translated transform is sampled in world units", "[level_set]") {
  // a sphere off the origin, saved and read: same samples as the exact sphere
  LevelSetSettings s;
  s.voxel_size = 2e-4;
  s.exterior_band = 1e-3;
  s.interior_band = 1e-3;
  const Vec3 c(-0.031, 0.0207, 0.5);  // far from the origin, negative coordinates too
  const LevelSetShape shape(LevelSet::sphere(c, 0.003, s));
  std::mt19937_64 rng(6);
  for (int k = 0; k < 2000; ++k) {
    const Vec3 n = random_direction(rng);
    SurfaceSample out;
    REQUIRE(shape.sample(c + 0.0035 * n, 1.0, out));
    CHECK(out.distance == Approx(0.0005).margin(0.02 * s.voxel_size));
  }
}

TEST_CASE("a miss's free travel is a true bound: no point that near can hit", "[level_set]") {
  // the study's shaft as a meshed cylinder at 0.3 mm voxels
  LevelSetSettings ls;
  ls.voxel_size = 3e-4;
  ls.exterior_band = 3e-3;
  ls.interior_band = 1e-3;
  const LevelSetShape shape(LevelSet::from_mesh(test::capped_cylinder_mesh(kX0, kX1, kR, 96), ls),
                            "cylinder");
  // a distance field: its slope is 1, and the bound may not be much looser
  CHECK(shape.lipschitz() >= 1.0);
  CHECK(shape.lipschitz() < 1.8);

  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  std::uniform_real_distribution<double> f(0.0, 1.0);
  const double reach = 2.2e-3;  // a particle's radius and cohesion range
  int misses = 0, bounded = 0, checked = 0, hits_inside_bound = 0;
  double largest_ratio = 0;  // free travel / (exact distance - reach): how tight it is
  for (int n = 0; n < 4000; ++n) {
    const Vec3 p(u(rng), u(rng), u(rng));
    SurfaceSample s;
    double travel = -1;
    if (shape.sample_or_free_travel(p, reach, s, travel)) {
      CHECK(s.distance < reach);
      continue;
    }
    ++misses;
    REQUIRE(travel >= 0);
    SurfaceSample again;
    CHECK_FALSE(shape.sample(p, reach, again));  // the same answer as sample()
    if (travel == 0) continue;
    ++bounded;
    // (away from reach's edge, where the 96-gon's few um off the circle count)
    const double exact = test::cylinder_sdf(p, kX0, kX1, kR);
    if (exact - reach > 5e-4) largest_ratio = std::max(largest_ratio, travel / (exact - reach));
    // points anywhere within the free travel, most on its edge
    for (int k = 0; k < 20; ++k) {
      const double r = travel * (k < 15 ? 0.999999 : f(rng));
      SurfaceSample q;
      ++checked;
      if (shape.sample(p + r * random_direction(rng), reach, q)) ++hits_inside_bound;
    }
  }
  INFO(misses << " misses, " << bounded << " with a free travel, " << checked
              << " points checked; largest free travel / true clearance " << largest_ratio);
  CHECK(hits_inside_bound == 0);
  // useful, not only safe: most misses may skip, and by a fair share of the clearance
  CHECK(bounded > 0.9 * misses);
  CHECK(largest_ratio > 0.5);
  CHECK(largest_ratio < 1.05);  // never much past the true clearance (voxel error aside)
}
