// Screws as wall bodies in scenes: a sphere in the blade-shaft corner feels
// two contacts (the blade level set and the exact shaft), and the study's
// screws A, B, C (shape = "screw") and a custom STL screw (shape = "mesh")
// turn inside a casing with particles that collide with them: none passes
// through the blade, and the screw conveys them along its axis. The exact
// mesh distance (MeshDistance) is the independent reference throughout.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "io/design_file.h"
#include "dem/simulation.h"
#include "geometry/mesh_distance.h"
#include "io/builtin_designs.h"
#include "io/mesh_io.h"
#include "screws/blade_mesh.h"
#include "screws/blade_profile.h"
#include "screws/design.h"
#include "support.h"

using namespace screwdem;
using test::TestEffects;

namespace {

constexpr double kR = 0.002;  // m, the study's particle radius
const double kEstar = 1e8 / (2 * (1 - 0.3 * 0.3));
const double kHertz = 4.0 / 3.0 * kEstar * std::sqrt(kR);  // N / m^1.5, sphere on a flat wall

// level sets built here stay in the build tree
std::string test_folder(const std::string& name) {
  const std::string dir = std::string(SCREWDEM_BINARY_DIR) + "/test-screw-bodies/" + name;
  std::filesystem::create_directories(dir);
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  return dir;
}

std::string vec(const Vec3& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.17g, %.17g, %.17g]", v.x(), v.y(), v.z());
  return buf;
}

std::string plane_wall(const std::string& name, const Vec3& point, const Vec3& normal) {
  return "[[walls]]\nname = \"" + name +
         "\"\nmaterial = \"glass\"\nshape = \"plane\"\npoint = " + vec(point) +
         "\nnormal = " + vec(normal) + "\n";
}

// ---- a sphere in the blade-shaft corner ----

// two turns of screw A about x, 72 mm long: a small grid, the same blade and shaft
const char* kShortA =
    "name = \"A-short\"\nstart = -0.036\nlength = 0.072\n"
    "[blade]\nstart = -0.035\nturns = 1.5\n[[blade.pitches]]\nradius = 0.019\n";

// The reference is a plane contact, so the blade must be one plane wherever
// the level set's stencil reads: a coarse mesh (16 facets per turn) has flat
// triangles millimetres across. (The default 128 x 4 mesh splits twisted
// quads 0.4 mm wide into triangles that fold by up to about 20 degrees near
// the root, so its exact normal jumps every fraction of a millimetre.)
constexpr int kFacets = 16;

struct Corner {
  Vec3 centre;                          // m
  Vec3 blade_normal;                    // unit, from the blade toward the centre (exact)
  Vec3 shaft_normal;                    // unit, radial
  double blade_overlap, shaft_overlap;  // m
};

// true when the exact closest points of a 0.6 mm cube of points about `c`
// all lie inside one flat facet: the level set's stencil reads a plane there
bool flat_around(const TriangleMesh& mesh, const MeshDistance& blade, const Vec3& c) {
  const MeshClosest m = blade.closest(c);
  const Vec3 a = mesh.corner(m.triangle, 0), b = mesh.corner(m.triangle, 1);
  const Vec3 n = (b - a).cross(mesh.corner(m.triangle, 2) - a).normalized();
  for (int k = 0; k < 9; ++k) {
    const Vec3 q = k == 8 ? c : c + 0.3e-3 * Vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    if (blade.closest(q).normal.dot(n) < 1 - 1e-12) return false;
  }
  return true;
}

// a centre with shaft overlap `ds` and exact blade overlap `db` (MeshDistance
// to the blade mesh), on the +axis side of the blade face, at the first body
// angle from `theta` on where the blade is flat about it
Corner place_in_corner(const ScrewDesign& d, const TriangleMesh& mesh, const MeshDistance& blade,
                       double theta, double db, double ds) {
  const double r = d.shaft_radius() + kR - ds;
  const auto blades = blade_profiles(d);
  for (int step = 0; step < 600; ++step) {
    const double th = theta + 0.005 * step;
    const BladeCrossing c = nearest_blade_crossing(blades, th, 0.0);
    if (c.flight < 0) continue;
    // the exact distance grows with s from the face: bisect for R - db
    double lo = c.axial + 0.5 * d.blade_thickness, hi = lo + 2 * kR;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      (blade.signed_distance(d.point(r, th, mid)) < kR - db ? lo : hi) = mid;
    }
    const Vec3 centre = d.point(r, th, 0.5 * (lo + hi));
    if (!flat_around(mesh, blade, centre)) continue;
    Corner out;
    out.centre = centre;
    const MeshClosest m = blade.closest(centre);
    out.blade_normal = m.normal;
    out.blade_overlap = kR - m.distance;
    const Vec3 cr = centre - d.axis * centre.dot(d.axis);
    out.shaft_normal = cr.normalized();
    out.shaft_overlap = d.shaft_radius() + kR - cr.norm();
    // the closest point is on the face, above the shaft: a clean blade contact
    const Vec3 radial = m.point - d.axis * m.point.dot(d.axis);
    REQUIRE(radial.norm() > d.shaft_radius() + 0.5e-3);
    return out;
  }
  FAIL("no flat facet of the blade found from theta = " << theta);
  return {};
}

// contact force on one particle at `centre` in a static scene (no gravity)
Vec3 static_force(const std::string& walls, const Vec3& centre) {
  TestEffects fx;
  fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(
      fx, "[domain]\nmin = [-0.05, -0.05, -0.05]\nmax = [0.05, 0.05, 0.05]\n" + walls);
  Simulation sim(scene, 1);
  sim.add_particle(0, centre, Vec3::Zero());
  sim.refresh();
  return sim.state().particles.force[0];
}

// ---- screws turning in a casing ----

struct ConveyResult {
  double min_clearance = 1;        // m: smallest (exact distance to the blade - radius) seen
  double min_shaft_clearance = 1;  // m: the same for the exact shaft
  double mean_advance = 0;         // m along +x, over all particles
  double moved_fraction = 0;       // particles that moved more than 5 mm along +x
  std::uint64_t lost = 0;
  int checks = 0;
};

// a casing tube of 40 mm, end plates, and the screw wall `screw` (a TOML
// table body) turning at -600 rpm about +x, which conveys a right-handed
// screw toward +x
std::string casing_and_turning_screw(const std::string& screw) {
  return "[domain]\nmin = [-0.16, -0.03, -0.03]\nmax = [0.16, 0.03, 0.03]\n"
         "[[walls]]\nname = \"casing\"\nmaterial = \"glass\"\nshape = \"cylinder\"\n"
         "start = [-0.151, 0, 0]\nend = [0.151, 0, 0]\nradius = 0.020\n" +
         plane_wall("back", Vec3(-0.150, 0, 0), Vec3::UnitX()) +
         plane_wall("front", Vec3(0.150, 0, 0), -Vec3::UnitX()) +
         "[[walls]]\nname = \"screw\"\nmaterial = \"glass\"\n" + screw +
         "[walls.motion]\ntype = \"rotation\"\naxis = [1, 0, 0]\nrpm = -600\n";
}

// casing_and_turning_screw(screw); `particles` dropped in the channel over x in [-60, 60] mm
// at places clear of the blade; run for `duration` s, checking every 10
// steps every particle's exact distance to `reference` (the mesh, body frame)
ConveyResult convey(const std::string& screw, const TriangleMesh& reference, double shaft_radius,
                    int particles, double duration) {
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = true;
  const std::string walls = casing_and_turning_screw(screw) +
                            "[contact]\nrolling_friction = 0.01\n[run]\nduration = 100\n";
  const Scene scene = test::make_scene(fx, walls);
  const MeshDistance exact(reference);
  Simulation sim(scene, 1);

  // places clear of the blade, the shaft, the casing and each other
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> placed;
  for (int tries = 0; int(placed.size()) < particles && tries < 200000; ++tries) {
    const double r = std::sqrt(0.0085 * 0.0085 + (0.0175 * 0.0175 - 0.0085 * 0.0085) * u(rng));
    const double a = 2 * M_PI * u(rng);
    const Vec3 p(-0.06 + 0.12 * u(rng), r * std::cos(a), r * std::sin(a));
    if (exact.signed_distance(p) < kR + 0.2e-3) continue;
    bool free = true;
    for (const Vec3& q : placed) free = free && (p - q).norm() > 2 * kR + 0.1e-3;
    if (free) placed.push_back(p);
  }
  REQUIRE(int(placed.size()) == particles);
  for (const Vec3& p : placed) sim.add_particle(0, p, Vec3::Zero());
  sim.refresh();

  ConveyResult out;
  const int screw_body = int(scene.bodies.size()) - 1;
  const Vec3 o = scene.bodies[screw_body].motion.axis_origin;
  auto check = [&]() {
    const auto& st = sim.state();
    const Mat3 back = st.poses[screw_body].rotation.transpose();
    for (std::size_t i = 0; i < st.particles.size(); ++i) {
      const Vec3 body = o + back * (st.particles.position[i] - o);
      out.min_clearance = std::min(out.min_clearance, exact.signed_distance(body) - kR);
      const double radial = std::hypot(body.y(), body.z());
      out.min_shaft_clearance = std::min(out.min_shaft_clearance, radial - shaft_radius - kR);
    }
    ++out.checks;
  };
  check();
  while (sim.state().time < duration) {
    for (int k = 0; k < 10; ++k) sim.step();
    check();
  }
  // the screw conveys: particles advance along +x
  const auto& p = sim.state().particles;
  std::size_t moved = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.position[i].x() - placed[p.id[i]].x();
    out.mean_advance += dx / double(p.size());
    moved += dx > 5e-3;
  }
  out.moved_fraction = double(moved) / double(p.size());
  out.lost = sim.state().ledger.lost + sim.state().ledger.discharged;
  return out;
}

// what every turning screw must show
void check_conveyed(const ConveyResult& r) {
  INFO("smallest clearance to the blade "
       << r.min_clearance * 1e3 << " mm, to the shaft " << r.min_shaft_clearance * 1e3
       << " mm; mean advance " << r.mean_advance * 1e3 << " mm, " << r.moved_fraction * 100
       << " % moved > 5 mm; " << r.checks << " checks");
  // no centre passes into the blade: the deepest overlap stays a Hertz overlap
  CHECK(r.min_clearance > -0.2e-3);
  CHECK(r.min_shaft_clearance > -0.2e-3);
  CHECK(r.lost == 0);
  CHECK(r.checks > 100);
  // the turning screw pushes them along its axis
  CHECK(r.mean_advance > 5e-3);
  CHECK(r.moved_fraction > 0.3);
}

// one of the study's screws as a scene builds it: blade level set, exact shaft
void study_screw(const char* name) {
  test_folder("study");
  const ScrewDesign d = design_by_name_or_file(name);
  const TriangleMesh blade = generate_blade_mesh(d).mesh;
  const std::string screw =
      std::string("shape = \"screw\"\ndesign = \"") + name + "\"\nvoxel_size = 3e-4\n";
  const ConveyResult r = convey(screw, blade, d.shaft_radius(), 300, 0.15);
  check_conveyed(r);
}

}  // namespace

TEST_CASE("a sphere in the blade-shaft corner feels blade and shaft as two plane contacts",
          "[screw_bodies]") {
  const std::string dir = test_folder("corner");
  const std::string design_file = dir + "/A-short.toml";
  std::ofstream(design_file) << kShortA;
  const ScrewDesign d = read_design_file(design_file);
  MeshResolution res;
  res.facets_per_turn = kFacets;
  const TriangleMesh mesh = generate_blade_mesh(d, res).mesh;
  const MeshDistance blade(mesh);
  const std::string screw =
      "[[walls]]\nname = \"screw\"\nmaterial = \"glass\"\nshape = \"screw\"\ndesign = \"" +
      design_file + "\"\nvoxel_size = 2e-4\nfacets_per_turn = " + std::to_string(kFacets) + "\n";
  // overlaps of blade and shaft, at three body angles
  struct Case {
    double theta, blade, shaft;
  };
  for (const Case& c :
       {Case{M_PI / 2, 1e-4, 1e-4}, Case{2.0, 0.5e-4, 1.5e-4}, Case{4.0, 1.5e-4, 0.5e-4}}) {
    const Corner k = place_in_corner(d, mesh, blade, c.theta, c.blade, c.shaft);
    INFO("theta " << c.theta << " rad, overlaps " << k.blade_overlap * 1e3 << " mm (blade), "
                  << k.shaft_overlap * 1e3 << " mm (shaft)");
    REQUIRE(k.blade_overlap == Approx(c.blade).epsilon(1e-6));
    REQUIRE(k.shaft_overlap == Approx(c.shaft).epsilon(1e-6));
    // the two contacts are far from parallel: a real corner
    CHECK(std::abs(k.blade_normal.dot(k.shaft_normal)) < 0.2);

    const Vec3 screw_force = static_force(screw, k.centre);
    // two independent planes with the same overlaps and normals
    const Vec3 planes_force = static_force(
        plane_wall("blade plane", k.centre - (kR - k.blade_overlap) * k.blade_normal,
                   k.blade_normal) +
            plane_wall("shaft plane", k.centre - (kR - k.shaft_overlap) * k.shaft_normal,
                       k.shaft_normal),
        k.centre);
    const Vec3 hertz = kHertz * (std::pow(k.blade_overlap, 1.5) * k.blade_normal +
                                 std::pow(k.shaft_overlap, 1.5) * k.shaft_normal);
    INFO("screw body " << screw_force.transpose() << " N, two planes " << planes_force.transpose()
                       << " N, Hertz " << hertz.transpose() << " N");
    CHECK((planes_force - hertz).norm() < 1e-9 * hertz.norm());
    CHECK((screw_force - planes_force).norm() < 0.01 * planes_force.norm());
    // and each contact on its own: the force along each normal's own share
    CHECK(screw_force.dot(k.shaft_normal) ==
          Approx(planes_force.dot(k.shaft_normal)).epsilon(0.01));
    CHECK(screw_force.dot(k.blade_normal) ==
          Approx(planes_force.dot(k.blade_normal)).epsilon(0.01));
  }
}

TEST_CASE("screw A turns in its casing: particles collide with it and are conveyed",
          "[screw_bodies]") {
  study_screw("A");
}

TEST_CASE("screw B turns in its casing: particles collide with it and are conveyed",
          "[screw_bodies]") {
  study_screw("B");
}

TEST_CASE("screw C turns in its casing: particles collide with it and are conveyed",
          "[screw_bodies]") {
  study_screw("C");
}

TEST_CASE("a custom screw from an STL file turns as a mesh wall and conveys particles",
          "[screw_bodies]") {
  const std::string dir = test_folder("custom");
  // design D (variable pitch, three blade heights), shaft and blade as one
  // closed mesh in a binary STL, read back as a scene's mesh wall
  const ScrewDesign d = design_by_name_or_file("D");
  const std::string file = dir + "/D.stl";
  write_mesh(generate_screw_mesh(d).mesh, file, MeshFormat::stl_binary);
  const TriangleMesh from_file = read_mesh(file);
  const std::string screw = "shape = \"mesh\"\nfile = \"" + file + "\"\nvoxel_size = 3e-4\n";
  const ConveyResult r = convey(screw, from_file, d.shaft_radius(), 300, 0.15);
  check_conveyed(r);
}

TEST_CASE("skipping wall queries within a miss's free travel changes nothing, bit for bit",
          "[screw_bodies]") {
  // screw A turning in its casing with 300 particles, once with the skip
  // ([neighbours] wall_free_travel, the default) and once querying every
  // wall every step: the same particles, velocities and screw torque
  TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = fx.cohesion = true;
  auto scene_with = [&](bool skip) {
    const std::string walls =
        casing_and_turning_screw("shape = \"screw\"\ndesign = \"A\"\nvoxel_size = 3e-4\n") +
        "[contact]\nrolling_friction = 0.01\ncohesion = 5\n[run]\nduration = 100\n"
        "[neighbours]\nwall_free_travel = " +
        std::string(skip ? "true" : "false") + "\n";
    return test::make_scene(fx, walls);
  };
  const Scene with_skip = scene_with(true), without = scene_with(false);
  REQUIRE(with_skip.wall_free_travel);
  REQUIRE_FALSE(without.wall_free_travel);
  Simulation a(with_skip, 1), b(without, 1);
  // places in the channel clear of the blade and of each other
  const MeshDistance blade(generate_blade_mesh(design_by_name_or_file("A")).mesh);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> placed;
  for (int tries = 0; placed.size() < 300 && tries < 200000; ++tries) {
    const double r = 0.0085 + 0.009 * u(rng), t = 2 * M_PI * u(rng);
    const Vec3 p(-0.06 + 0.12 * u(rng), r * std::cos(t), r * std::sin(t));
    if (blade.signed_distance(p) < kR + 0.1e-3) continue;
    bool free = true;
    for (const Vec3& q : placed) free = free && (p - q).norm() > 2 * kR + 0.1e-3;
    if (!free) continue;
    placed.push_back(p);
    a.add_particle(0, p, Vec3::Zero());
    b.add_particle(0, p, Vec3::Zero());
  }
  REQUIRE(placed.size() == 300);
  a.refresh();
  b.refresh();
  std::size_t skipping = 0, entries = 0;
  for (int k = 0; k < 3000; ++k) {
    a.step();
    b.step();
    if (k % 100 == 0) {
      for (double room : a.state().walls.free_travel) skipping += room > 0;
      entries += a.state().walls.part.size();
    }
  }
  const Particles& pa = a.state().particles;
  const Particles& pb = b.state().particles;
  REQUIRE(pa.size() == pb.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < pa.size(); ++i)
    differ += pa.position[i] != pb.position[i] || pa.velocity[i] != pb.velocity[i] ||
              pa.angular_velocity[i] != pb.angular_velocity[i];
  CHECK(differ == 0);
  CHECK(a.state().body_torque.back() == b.state().body_torque.back());
  // the skip did happen: a good share of the wall entries were between queries
  INFO(skipping << " of " << entries << " wall entries skipping at the samples");
  CHECK(skipping > entries / 5);
}
