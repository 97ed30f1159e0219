// Screw meshes: closed and outward for the study's screws and variants, blade
// volume and area against the helicoid integrals, the meshed tip radius
// against the design, handedness.
//
// Resolution used here (the default): 128 facets per turn, 4 radial and 1
// thickness division, shaft edges at most 4 mm along the axis.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "io/design_file.h"
#include "core/error.h"
#include "mesh_edges.h"
#include "screws/blade_mesh.h"
#include "screws/blade_profile.h"
#include "screws/design.h"
#include "screws/screw_metrics.h"

using namespace screwdem;

namespace {

constexpr double kPi = std::numbers::pi;

ScrewDesign study(const std::string& name) {
  return read_design_file(std::string(SCREWDEM_SOURCE_DIR) + "/screws/designs/" + name + ".toml");
}

// the variants a mesh must survive, by name
ScrewDesign variant(const std::string& name) {
  if (name == "B two flights left") {
    ScrewDesign d = study("B");
    d.flights = 2;
    d.handedness = Handedness::left;
    return d;
  }
  if (name == "C blended") {
    ScrewDesign d = study("C");
    d.transition = 0.1;
    return d;
  }
  if (name == "B fractional turns, tilted axis") {
    ScrewDesign d = study("B");
    d.blade_turns = 5.37;
    d.origin = Vec3(0.01, -0.02, 0.03);
    d.axis = Vec3(1, 1, 1).normalized();
    d.zero_direction = Vec3(1, -1, 0).normalized();
    return d;
  }
  if (name == "D two flights") {
    ScrewDesign d = study("D");
    d.flights = 2;
    return d;
  }
  if (name == "three steps, thick rim") {
    ScrewDesign d = study("D");
    d.transition = 0;
    return d;
  }
  return study(name);
}

// body angle (radians in [0, 2 pi)), radius and axial position of a point
struct Cyl {
  double theta, r, s;
};

Cyl cylindrical(const ScrewDesign& d, const Vec3& p) {
  const Vec3 q = p - d.origin;
  const double s = q.dot(d.axis);
  const double x = q.dot(d.zero_direction), y = q.dot(d.quarter_direction());
  double theta = std::atan2(y, x);
  if (theta < 0) theta += 2 * kPi;
  return {theta, std::hypot(x, y), s};
}

}  // namespace

TEST_CASE("screw meshes of A, B, C, D and variants are closed and outward", "[screws]") {
  for (const char* name :
       {"A", "B", "C", "D", "B two flights left", "C blended", "B fractional turns, tilted axis",
        "D two flights", "three steps, thick rim"}) {
    INFO("design " << name);
    const ScrewDesign d = variant(name);
    MeshResolution res;
    if (std::string(name) == "three steps, thick rim") {
      res.thickness_divisions = 3;
      res.radial_divisions = 2;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const ScrewMesh m = generate_screw_mesh(d, res);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    WARN(name << ": " << m.mesh.size() << " triangles, " << m.mesh.vertices.size() << " vertices, "
              << ms << " ms");
    const test::EdgeReport e = test::check_edges(m.mesh);
    INFO(e.first_problem);
    CHECK(e.bad_edges == 0);
    CHECK(e.degenerate == 0);
    // Euler characteristic of a sphere-like closed surface: V - E + F = 2
    CHECK(static_cast<long>(m.mesh.vertices.size()) - static_cast<long>(e.edges) +
              static_cast<long>(m.mesh.size()) ==
          2);
    CHECK(mesh_integrals(m.mesh).volume > 0);

    // rim triangles (all corners at the tip radius, off the shaft) face away from the axis
    const auto profiles = blade_profiles(d);
    std::size_t rim = 0, inward = 0;
    for (std::size_t t = 0; t < m.mesh.size(); ++t) {
      bool on_rim = true;
      Vec3 c = Vec3::Zero();
      for (int k = 0; k < 3; ++k) {
        const Cyl q = cylindrical(d, m.mesh.corner(t, k));
        const BladeCrossing x = nearest_blade_crossing(profiles, q.theta, q.s);
        on_rim = on_rim && q.r > d.shaft_radius() + 1e-4 && std::abs(q.r - x.radius) < 1e-9;
        c += m.mesh.corner(t, k) / 3.0;
      }
      if (!on_rim) continue;
      ++rim;
      const Vec3 n = (m.mesh.corner(t, 1) - m.mesh.corner(t, 0))
                         .cross(m.mesh.corner(t, 2) - m.mesh.corner(t, 0));
      const Vec3 q = c - d.origin;
      if (n.dot(q - q.dot(d.axis) * d.axis) <= 0) ++inward;
    }
    CHECK(rim > 100);
    CHECK(inward == 0);
  }
}

TEST_CASE("random designs mesh closed and outward", "[screws]") {
  std::mt19937 rng(20190845);
  auto uniform = [&rng](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto pick = [&rng](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  int meshed = 0;
  for (int trial = 0; trial < 60; ++trial) {
    ScrewDesign d;
    d.name = "random " + std::to_string(trial);
    d.flights = pick(1, 2);
    d.handedness = pick(0, 1) ? Handedness::right : Handedness::left;
    d.shaft_diameter = uniform(0.008, 0.016);
    d.pitch.clear();
    const int points = pick(1, 3);
    for (int i = 0; i < points; ++i) d.pitch.push_back({-0.15 + 0.3 * i / points, uniform(0.02, 0.05)});
    double min_pitch = 1;
    for (const PitchPoint& p : d.pitch) min_pitch = std::min(min_pitch, p.pitch);
    d.blade_thickness = uniform(0.1, 0.8) * min_pitch / d.flights;
    d.transition = pick(0, 1) ? 0.0 : uniform(0.005, 0.05);
    d.patterns.clear();
    for (int n = pick(1, 3); n > 0; --n) {
      PitchPattern pat;
      const int segs = pick(1, 4);
      double from = 0;
      for (int k = 0; k < segs; ++k) {
        const double to = k + 1 == segs ? 1.0 : from + uniform(0.1, (1.0 - from) / (segs - k));
        pat.segments.push_back({from, to, uniform(d.shaft_radius() + 0.0005, 0.025)});
        from = to;
      }
      d.patterns.push_back(pat);
    }
    d.blade_start = d.start + uniform(0.0002, 0.01);
    const double room = turns_between(d, d.blade_start + 0.5 * d.blade_thickness,
                                      d.end() - 0.0002 - 0.5 * d.blade_thickness);
    d.blade_turns = uniform(0.05, 1.0) * room;
    try {
      validate_design(d);
    } catch (const Error&) {
      continue;  // e.g. a transition wider than a stretch that a pitch boundary cut short
    }
    MeshResolution res;
    res.facets_per_turn = pick(8, 61);
    res.radial_divisions = pick(1, 4);
    res.thickness_divisions = pick(1, 3);
    res.shaft_spacing = pick(0, 1) ? 0.0 : uniform(0.002, 0.02);
    INFO(d.name << ", " << res.facets_per_turn << " facets per turn");
    const ScrewMesh m = generate_screw_mesh(d, res);
    const test::EdgeReport e = test::check_edges(m.mesh);
    INFO(e.first_problem);
    CHECK(e.closed());
    CHECK(static_cast<long>(m.mesh.vertices.size()) - static_cast<long>(e.edges) +
              static_cast<long>(m.mesh.size()) ==
          2);
    CHECK(mesh_integrals(m.mesh).volume - m.shaft_volume > 0);
    ++meshed;
  }
  CHECK(meshed >= 40);
}

TEST_CASE("a coarse screw mesh does not intersect itself", "[screws]") {
  for (const char* name : {"B", "C blended", "B two flights left"}) {
    INFO("design " << name);
    ScrewDesign d = variant(name);
    d.blade_turns = 2;  // a short screw keeps the brute-force check quick
    MeshResolution res;
    res.facets_per_turn = 24;
    res.radial_divisions = 2;
    res.shaft_spacing = 0.01;
    const ScrewMesh m = generate_screw_mesh(d, res);
    CHECK(test::check_edges(m.mesh).closed());
    CHECK(test::count_crossings(m.mesh) == 0);
  }
}

TEST_CASE("blade volume and area match the helicoid integrals within 0.15 %", "[screws]") {
  // closed forms for constant radius R and pitch p over one turn, r_s the shaft radius:
  //   volume = t pi (R^2 - r_s^2)
  //   face   = 2 pi [F(R) - F(r_s)], F(r) = (r sqrt(r^2 + c^2) + c^2 ln(r + sqrt(r^2 + c^2))) / 2,
  //   c = p / 2 pi
  const double rs = 0.006, R = 0.019, t = 0.002, c = 0.036 / (2 * kPi);
  auto F = [c](double r) {
    return 0.5 * (r * std::sqrt(r * r + c * c) + c * c * std::log(r + std::sqrt(r * r + c * c)));
  };
  const BladeIntegrals a = blade_integrals(study("A"));
  CHECK(a.volume == Approx(8 * t * kPi * (R * R - rs * rs)).epsilon(1e-10));
  CHECK(a.face_area == Approx(2 * 8 * 2 * kPi * (F(R) - F(rs))).epsilon(1e-10));
  CHECK(a.rim_area == Approx(t * R * 16 * kPi).epsilon(1e-10));

  // the mesh's chords at 128 facets a turn fall short of the circle by
  // (2 pi / 128)^2 / 6 = 4.0e-4 of the area (measured: volumes -4.0e-4 to
  // -6.5e-4, areas +1.4e-4 to +6.9e-4)
  constexpr double kMeshShare = 0.0015;
  for (const char* name :
       {"A", "B", "C", "D", "B two flights left", "C blended", "D two flights"}) {
    INFO("design " << name);
    const ScrewDesign d = variant(name);
    const BladeIntegrals exact = blade_integrals(d);
    // the blade alone, closed at its root on the shaft prism
    const ScrewMesh blade = generate_blade_mesh(d);
    CHECK(test::check_edges(blade.mesh).closed());
    const MeshIntegrals mb = mesh_integrals(blade.mesh);
    CHECK(mb.volume == Approx(exact.volume).epsilon(kMeshShare));
    CHECK(mb.area == Approx(exact.closed_area()).epsilon(kMeshShare));
    // the whole screw less its exactly known polygonal shaft
    const ScrewMesh whole = generate_screw_mesh(d);
    const MeshIntegrals mw = mesh_integrals(whole.mesh);
    CHECK(mw.volume - whole.shaft_volume == Approx(exact.volume).epsilon(kMeshShare));
    const ScrewIntegrals si = screw_integrals(d);
    CHECK(mw.volume == Approx(si.volume).epsilon(kMeshShare));
    CHECK(mw.area == Approx(si.area).epsilon(kMeshShare));
    WARN(name << ": blade volume mesh/exact - 1 = " << mb.volume / exact.volume - 1
              << ", blade area mesh/exact - 1 = " << mb.area / exact.closed_area() - 1
              << ", screw area mesh/exact - 1 = " << mw.area / si.area - 1);
  }
}

TEST_CASE("the meshed blade tip radius equals the design at 100 angles", "[screws]") {
  for (const char* name : {"B", "C", "D", "C blended"}) {
    INFO("design " << name);
    const ScrewDesign d = variant(name);
    const BladeProfile p = blade_profiles(d).front();
    const ScrewMesh m = generate_screw_mesh(d);
    std::vector<Cyl> verts;
    for (const Vec3& v : m.mesh.vertices) verts.push_back(cylindrical(d, v));
    const double facet = 2 * kPi / 128;
    int compared = 0;
    for (int i = 0; i < 100; ++i) {
      // angles along the blade, kept a facet away from sharp steps
      const double phi = p.total_angle * (i + 0.37) / 100;
      bool near_step = false;
      for (double st : p.steps()) near_step = near_step || std::abs(st - phi) < 1.5 * facet;
      if (near_step) continue;
      const double theta = std::fmod(p.body_angle(phi) + 8 * kPi, 2 * kPi);
      const double s = p.axial(phi);
      // the largest radius of the blade's vertices within half a facet of that angle
      double rmax = 0;
      for (const Cyl& q : verts) {
        double dtheta = std::abs(q.theta - theta);
        dtheta = std::min(dtheta, 2 * kPi - dtheta);
        if (dtheta <= 0.5 * facet + 1e-12 && std::abs(q.s - s) < 0.5 * d.blade_thickness + 0.001)
          rmax = std::max(rmax, q.r);
      }
      // the design's radius there, allowing for its change over half a facet
      const double tol =
          1e-9 + 0.5 * facet * std::abs(p.radius_slope(phi)) * 1.5 + (d.transition > 0 ? 2e-5 : 0);
      CHECK(rmax == Approx(p.radius(phi)).margin(tol));
      ++compared;
    }
    CHECK(compared >= 80);
  }
}

TEST_CASE("handedness of the mesh: a right-handed blade advances +x as theta grows about +x",
          "[screws]") {
  for (Handedness hand : {Handedness::right, Handedness::left}) {
    ScrewDesign d = study("A");
    d.handedness = hand;
    const ScrewMesh m = generate_screw_mesh(d);
    // tip vertices of the first turn: the axial position follows +/- p theta / 2 pi
    int checked = 0;
    for (const Vec3& v : m.mesh.vertices) {
      const Cyl q = cylindrical(d, v);
      if (std::abs(q.r - 0.019) > 1e-9 || q.s > d.blade_start + 0.030) continue;
      const double lower = q.s - (d.blade_start);  // 0 or the thickness at theta = 0
      const double turn =
          hand == Handedness::right ? q.theta / (2 * kPi) : 1.0 - q.theta / (2 * kPi);
      const double expect = std::fmod(turn, 1.0) * 0.036;
      const bool on_lower =
          std::abs(lower - expect) < 1e-9 || std::abs(lower - expect - 0.036) < 1e-9;
      const bool on_upper = std::abs(lower - 0.002 - expect) < 1e-9 ||
                            std::abs(lower - 0.002 - expect - 0.036) < 1e-9;
      CHECK((on_lower || on_upper));
      ++checked;
    }
    CHECK(checked > 100);
  }
}

TEST_CASE("the tests' edge check finds a flipped triangle and a hole", "[screws]") {
  MeshResolution res;
  res.facets_per_turn = 16;
  ScrewDesign d = study("A");
  d.blade_turns = 1;
  TriangleMesh m = generate_screw_mesh(d, res).mesh;
  REQUIRE(test::check_edges(m).closed());
  std::swap(m.triangles[10][1], m.triangles[10][2]);
  CHECK(test::check_edges(m).bad_edges == 3);
  m.triangles.erase(m.triangles.begin() + 10);
  CHECK(test::check_edges(m).bad_edges == 3);
}

TEST_CASE("a bad mesh resolution is refused", "[screws]") {
  MeshResolution res;
  res.facets_per_turn = 4;
  CHECK_THROWS_WITH(generate_screw_mesh(study("A"), res), Catch::Contains("facets_per_turn"));
}

TEST_CASE("a mesh of too many triangles is refused before it is built", "[screws]") {
  // 900 turns of a 0.3 mm pitch at 4096 facets a turn: about 1e8 triangles
  ScrewDesign d = study("A");
  d.pitch = {{0.0, 3e-4}};
  d.blade_thickness = 2e-4;
  d.blade_turns = 900;
  REQUIRE_NOTHROW(validate_design(d));
  MeshResolution res;
  res.facets_per_turn = 4096;
  CHECK_THROWS_WITH(generate_screw_mesh(d, res),
                    Catch::Contains("design 'A'") && Catch::Contains("triangles") &&
                        Catch::Contains("900 turns") && Catch::Contains("more than the limit of 2e+07"));
  CHECK_THROWS_WITH(generate_blade_mesh(d, res), Catch::Contains("more than the limit"));
  // the study's own mesh is far below it
  CHECK(generate_screw_mesh(study("A")).mesh.size() < 200000);
}
