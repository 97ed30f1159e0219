// The LIGGGHTS export: the deck names the commands and values the scene
// maps to, the walls are closed outward solids whose inner faces are
// screwdem's surfaces, the damping maps onto LIGGGHTS's restitution without
// changing the rebound, and what cannot be exported is refused by name.
// None of it needs LIGGGHTS installed.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "dem/contact_law.h"
#include "dem/simulation.h"
#include "io/checkpoint.h"
#include "io/liggghts_export.h"
#include "io/scene_file.h"
#include "mesh_edges.h"
#include "support.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// the reduced feeder's walls and laws with a coarse blade, so the level set is quick
std::string feeder_text(const std::string& sense, bool cohesion) {
  return "[scene]\nname = \"export-test\"\nthreads = 1\n"
         "[effects]\ncohesion = " +
         std::string(cohesion ? "true" : "false") +
         "\n"
         "[[materials]]\nname = \"powder\"\n[[materials]]\nname = \"steel\"\n"
         "[contact]\nnormal_damping = 0.3\nsliding_friction = 0.3\nrolling_friction = 0.01\n"
         "cohesion = 5.0\n"
         "[[particle_types]]\nname = \"particle\"\nmaterial = \"powder\"\ndiameter = 0.004\n"
         "[feeder]\nbin_length = 0.072\nbin_width = 0.060\nbin_height = 0.100\n"
         "casing_length = 0.072\nwall_material = \"steel\"\nscrew = \"A\"\nvoxel_size = 0.0004\n"
         "facets_per_turn = 32\nparticles = 300\npour_depth = 0.03\nrefill = false\n"
         "rpm = 600\nsense = \"" +
         sense + "\"\n[run]\nduration = 0.05\n";
}

SceneSetup feeder(const std::string& sense = "conveying", bool cohesion = true) {
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  return read_setup_text(feeder_text(sense, cohesion), "export-test.toml");
}

// the same feeder with another bin (m) and floor height above the axis (m)
SceneSetup feeder_with_bin(double length, double width, double height, double floor) {
  std::string text = feeder_text("conveying", true);
  const std::string old_bin = "bin_length = 0.072\nbin_width = 0.060\nbin_height = 0.100\n";
  REQUIRE(text.find(old_bin) != std::string::npos);
  text.replace(text.find(old_bin), old_bin.size(),
               "bin_length = " + std::to_string(length) + "\nbin_width = " + std::to_string(width) +
                   "\nbin_height = " + std::to_string(height) +
                   "\nfloor_height = " + std::to_string(floor) + "\n");
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  return read_setup_text(text, "export-bin-test.toml");
}

// the smallest angle of any triangle of the mesh, degrees
double smallest_angle(const TriangleMesh& m) {
  double least = 180;
  for (std::size_t t = 0; t < m.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = m.corner(t, (k + 1) % 3) - m.corner(t, k);
      const Vec3 b = m.corner(t, (k + 2) % 3) - m.corner(t, k);
      least = std::min(
          least, std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI);
    }
  return least;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string scratch(const std::string& name) {
  const fs::path p = fs::path(SCREWDEM_BINARY_DIR) / "test-liggghts" / name;
  fs::remove_all(p);
  return p.string();
}

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (std::size_t t = 0; t < m.size(); ++t)
    v += m.corner(t, 0).dot(m.corner(t, 1).cross(m.corner(t, 2)));
  return v / 6;
}

// generalised winding number: 1 inside a closed outward mesh, 0 outside
double winding(const TriangleMesh& m, const Vec3& p) {
  double w = 0;
  for (std::size_t t = 0; t < m.size(); ++t) {
    const Vec3 a = m.corner(t, 0) - p, b = m.corner(t, 1) - p, c = m.corner(t, 2) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    w += 2 * std::atan2(a.dot(b.cross(c)),
                        la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return w / (4 * M_PI);
}

// the rebound of LIGGGHTS's damped Hertz contact (m* = E* = R* = 1, v = 1):
// F = -(4/3) x^1.5 - 2 sqrt(5/6) |beta| sqrt(2 sqrt(x)) v, RK4 to separation
double liggghts_rebound(double e) {
  const double l = std::log(e), beta = -l / std::sqrt(l * l + M_PI * M_PI);
  return test::unit_impact([beta](double x, double v) {
           const double xp = std::max(x, 0.0);
           return -(4.0 / 3.0) * std::pow(xp, 1.5) -
                  2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(2 * std::sqrt(xp)) * v;
         })
      .rebound;
}

}  // namespace

TEST_CASE("liggghts_restitution gives LIGGGHTS the damping screwdem uses", "[liggghts]") {
  for (double c_n : {0.05, 0.1, 0.3, 0.5, 0.7}) {
    CAPTURE(c_n);
    const double e = liggghts_restitution(c_n);
    REQUIRE(e > 0);
    REQUIRE(e < 1);
    // LIGGGHTS's beta from that restitution is c_n sqrt(0.9)
    const double l = std::log(e);
    CHECK(-l / std::sqrt(l * l + M_PI * M_PI) == Approx(c_n * std::sqrt(0.9)).epsilon(1e-12));
    // and the Hertz contact it damps rebounds as screwdem's does
    CHECK(liggghts_rebound(e) == Approx(restitution_of_damping(c_n)).epsilon(0.01));
  }
  CHECK(liggghts_restitution(0.0) == Approx(1.0));
  CHECK_THROWS_WITH(liggghts_restitution(1.1), Contains("normal damping c_n = 1.1"));
  CHECK_THROWS_WITH(liggghts_restitution(-0.1), Contains("normal damping c_n = -0.1"));
}

TEST_CASE("feeder_meshes are closed, outward and leave the hollow empty", "[liggghts]") {
  const SceneSetup setup = feeder();
  const double t = 0.001;
  const std::vector<ExportedMesh> meshes = feeder_meshes(setup, t, 32);
  std::vector<std::string> names;
  for (const ExportedMesh& m : meshes) names.push_back(m.name);
  CHECK(names == std::vector<std::string>{"bin_floor", "bin_back", "bin_front", "bin_side_y_min",
                                          "bin_side_y_max", "casing_trough", "casing_tube",
                                          "screw"});
  for (const ExportedMesh& m : meshes) {
    CAPTURE(m.name);
    const test::EdgeReport edges = test::check_edges(m.mesh);
    CAPTURE(edges.first_problem);
    CHECK(edges.closed());
    CHECK(signed_volume(m.mesh) > 0);
  }
  // points in the bin, trough and tube are inside no wall; points just
  // behind each of screwdem's surfaces are inside one
  auto inside_walls = [&](const Vec3& p) {
    int n = 0;
    for (const ExportedMesh& m : meshes)
      if (m.name != "screw" && winding(m.mesh, p) > 0.5) ++n;
    return n;
  };
  const double h = 0.5 * t;
  for (const Vec3& p :
       {Vec3(-0.036, 0, 0.05), Vec3(-0.070, -0.028, 0.001), Vec3(-0.002, 0.028, 0.099),
        Vec3(-0.036, 0, -0.019), Vec3(-0.036, 0.019, -0.001), Vec3(0.036, 0, 0.019),
        Vec3(0.036, 0, -0.019), Vec3(0.071, 0.013, 0.013), Vec3(0.001, 0, 0.019)}) {
    CAPTURE(p.transpose());
    CHECK(inside_walls(p) == 0);
  }
  for (const Vec3& p :
       {Vec3(-0.036, 0.025, -h), Vec3(-0.072 - h, 0, 0.05), Vec3(-0.072 - h, 0, -0.015),
        Vec3(h, 0.025, 0.05), Vec3(-0.036, -0.030 - h, 0.05), Vec3(-0.036, 0.030 + h, 0.05),
        Vec3(-0.036, 0, -0.020 - h), Vec3(0.036, 0, 0.020 + h), Vec3(0.036, 0, -0.020 - h)}) {
    CAPTURE(p.transpose());
    CHECK(inside_walls(p) == 1);
  }
  // the screw turned by a quarter turn about +x: every vertex (x, y, z)
  // moves to (x, -z, y), and the shape is kept
  const std::vector<ExportedMesh> turned = feeder_meshes(setup, t, 32, M_PI / 2);
  const TriangleMesh& before = meshes.back().mesh;
  const TriangleMesh& after = turned.back().mesh;
  REQUIRE(turned.back().name == "screw");
  REQUIRE(after.vertices.size() == before.vertices.size());
  REQUIRE(after.triangles == before.triangles);
  double worst = 0, moved = 0;
  for (std::size_t k = 0; k < before.vertices.size(); ++k) {
    const Vec3& v = before.vertices[k];
    worst = std::max(worst, (after.vertices[k] - Vec3(v.x(), -v.z(), v.y())).norm());
    moved = std::max(moved, (after.vertices[k] - v).norm());
  }
  CHECK(worst < 1e-12);
  CHECK(moved > 0.01);  // it did turn: the tips move by about 27 mm
  CHECK(signed_volume(after) == Approx(signed_volume(before)).epsilon(1e-9));
}

TEST_CASE("the walls have no slivers that LIGGGHTS refuses, from the reduced bin to the study's",
          "[liggghts]") {
  // LIGGGHTS aborts on a triangle with an angle under about 0.26 degrees and
  // warns under 0.5: thin slabs along tall or long walls, and rays from the
  // casing's opening to the top of a tall front wall, made such slivers
  struct Bin {
    double length, width, height, floor;
  };
  struct Cut {
    int facets;
    double thickness;
  };
  const double rc = 0.02;  // the casing's radius
  for (const Bin& b : {Bin{0.072, 0.060, 0.100, 0.0}, Bin{0.144, 0.090, 0.200, 0.0},
                       Bin{0.150, 0.150, 0.300, 0.0}, Bin{0.150, 0.150, 0.300, 0.010},
                       Bin{0.150, 0.150, 0.300, 0.0197}, Bin{0.150, 0.150, 0.300, 0.0205},
                       Bin{0.150, 0.150, 0.300, 0.025}})
    for (const Cut& c : {Cut{128, 0.001}, Cut{32, 0.001}, Cut{128, 0.00025}}) {
      CAPTURE(b.length, b.width, b.height, b.floor, c.facets, c.thickness);
      const SceneSetup setup = feeder_with_bin(b.length, b.width, b.height, b.floor);
      for (const ExportedMesh& m : feeder_meshes(setup, c.thickness, c.facets)) {
        if (m.name == "screw") continue;  // the generator's mesh, not the exporter's
        CAPTURE(m.name);
        const test::EdgeReport edges = test::check_edges(m.mesh);
        CAPTURE(edges.first_problem);
        CHECK(edges.closed());
        CHECK(signed_volume(m.mesh) > 0);
        CHECK(smallest_angle(m.mesh) > 1.0);
        // the cuts keep the shape: the back wall is a plain box behind the bin
        if (m.name == "bin_back") {
          const double t = c.thickness, yw = b.width / 2 + t, zb = std::min(b.floor, 0.0) - rc;
          CHECK(signed_volume(m.mesh) == Approx(t * 2 * yw * (b.height - zb + t)).epsilon(1e-9));
        }
        // the front wall from the axis up whatever the floor, the tube's upper
        // half open and widening at 45 degrees through the slab: a floor
        // above the axis leaves no gap between the trough's sides and the tube
        if (m.name == "bin_front") {
          const double t = c.thickness, yw = b.width / 2 + t;
          double lowest = 1;
          for (const Vec3& v : m.mesh.vertices) lowest = std::min(lowest, v.z());
          CHECK(lowest == Approx(0).margin(1e-12));
          // the half circle as the mesh's half polygon of facets / 2 sides
          const int half = c.facets / 2;
          const double opening = 0.5 * half * std::sin(M_PI / half) *
                                 (std::pow(rc + t, 3) - std::pow(rc, 3)) / 3;
          CHECK(signed_volume(m.mesh) ==
                Approx(t * 2 * yw * b.height - opening).margin(2e-3 * opening));
        }
      }
    }
  // and a wall far too thin for its bin is refused, not cut into millions
  CHECK_THROWS_WITH(feeder_meshes(feeder_with_bin(0.150, 0.150, 0.300, 0.0), 1e-7, 128),
                    Contains("give a thicker wall"));
}

TEST_CASE("the deck names the laws, materials, walls, motion and outlet of the scene",
          "[liggghts]") {
  const SceneSetup setup = feeder();
  LiggghtsExportOptions o;
  o.out_dir = scratch("deck");
  const LiggghtsExport r = export_liggghts(setup, o);
  const std::string deck = read_text(r.deck);
  CHECK(r.particles == 300);
  CHECK(r.dt == Approx(setup.scene.dt));
  CHECK(r.run_steps == static_cast<std::uint64_t>(std::llround(0.05 / setup.scene.dt)));
  CHECK(r.period == Approx(0.1));
  CHECK(r.meshes.size() == 8);
  for (const std::string& m : r.meshes) CHECK(fs::file_size(m) > 0);
  CHECK_THAT(deck, Contains("atom_style granular"));
  CHECK_THAT(
      deck,
      Contains(
          "pair_style gran model hertz tangential history cohesion sjkr rolling_friction cdt\n"));
  CHECK_THAT(
      deck,
      Contains(
          "fix walls all wall/gran model hertz tangential history cohesion sjkr rolling_friction "
          "cdt mesh n_meshes 8 meshes bin_floor bin_back"));
  CHECK_THAT(
      deck, Contains("fix m1 all property/global youngsModulus peratomtype 100000000 100000000\n"));
  CHECK_THAT(deck, Contains("fix m2 all property/global poissonsRatio peratomtype 0.3 0.3\n"));
  const std::string e = std::to_string(liggghts_restitution(0.3)).substr(0, 6);
  CHECK_THAT(deck, Contains("coefficientRestitution peratomtypepair 2 " + e));
  CHECK_THAT(deck, Contains("coefficientFriction peratomtypepair 2 0.3 0.3 0.3 0.3\n"));
  CHECK_THAT(deck, Contains("coefficientRollingFriction peratomtypepair 2 0.01 0.01 0.01 0.01\n"));
  CHECK_THAT(deck, Contains("cohesionEnergyDensity peratomtypepair 2 "));
  CHECK_THAT(deck, Contains("fix screw all mesh/surface file screw.stl type 2\n"));
  CHECK_THAT(deck, Contains("fix gravity all gravity 9.81 vector 0 0 -1\n"));
  CHECK_THAT(deck, Contains("insert/rate/region"));
  CHECK_THAT(deck, Contains("delete_atoms region outlet0"));
  // the screw turns right-handed about +x or -x, whichever the scene's speed is
  const Motion& m = setup.scene.bodies[setup.feeder.screw_body].motion;
  const std::string axis = m.speed > 0 ? "axis 1 0 0" : "axis -1 0 0";
  CHECK_THAT(deck, Contains("fix turn all move/mesh mesh screw rotate origin 0 0 0 " + axis +
                            " period 0.1\n"));
  CHECK(r.axis_sign == (m.speed > 0 ? 1 : -1));

  // the reverse sense turns the other way; without cohesion there is no sjkr
  const SceneSetup back = feeder("reverse", false);
  o.out_dir = scratch("reverse");
  const LiggghtsExport rb = export_liggghts(back, o);
  const std::string deck_b = read_text(rb.deck);
  CHECK(rb.axis_sign == -r.axis_sign);
  CHECK_THAT(deck_b,
             Contains("pair_style gran model hertz tangential history rolling_friction cdt\n"));
  CHECK_THAT(deck_b, !Contains("sjkr"));
  CHECK_THAT(deck_b, !Contains("cohesionEnergyDensity"));
}

TEST_CASE("a bed from a checkpoint becomes the deck's data file", "[liggghts]") {
  const SceneSetup setup = feeder();
  Simulation sim(setup.scene, 1);
  for (int k = 0; k < 100; ++k) sim.step();
  const std::size_t n = sim.state().particles.size();
  REQUIRE(n > 0);
  const std::string dir = scratch("bed");
  fs::create_directories(dir);
  const std::string bed = dir + "/settled.h5";
  write_checkpoint(bed, setup.scene, sim.state(), JobCounters{}, 1, "settled");
  LiggghtsExportOptions o;
  o.out_dir = dir + "/deck";
  o.bed = bed;
  const LiggghtsExport r = export_liggghts(setup, o);
  CHECK(r.particles == n);
  const std::string deck = read_text(r.deck), data = read_text(r.data);
  CHECK_THAT(deck, Contains("read_data bed.data\n"));
  CHECK_THAT(deck, !Contains("insert/rate/region"));
  CHECK_THAT(data, Contains(std::to_string(n) + " atoms\n2 atom types\n"));
  // one line per particle in Atoms and in Velocities
  std::istringstream lines(data);
  std::string line;
  std::size_t rows = 0;
  while (std::getline(lines, line))
    if (!line.empty() && std::isdigit(static_cast<unsigned char>(line[0])) &&
        line.find("atom") == std::string::npos)
      ++rows;
  CHECK(rows == 2 * n);
}

TEST_CASE("what cannot be exported is refused by name", "[liggghts]") {
  const SceneSetup setup = feeder();
  LiggghtsExportOptions o;
  o.out_dir = scratch("bad");
  o.cohesion = "maybe";
  CHECK_THROWS_WITH(export_liggghts(setup, o), Contains("cohesion 'maybe'"));
  CHECK_THROWS_WITH(feeder_meshes(setup, 0.0, 32), Contains("wall thickness 0"));
  CHECK_THROWS_WITH(feeder_meshes(setup, 0.001, 31), Contains("facets per turn 31"));
  o.cohesion = "auto";
  o.bed = scratch("missing") + "/settled.h5";
  CHECK_THROWS_WITH(export_liggghts(setup, o), Contains("settled.h5"));
  o.bed.clear();
  o.out_dir = "/proc/screwdem-cannot-write-here";
  CHECK_THROWS_WITH(export_liggghts(setup, o), Contains("/proc/screwdem-cannot-write-here"));

  const SceneSetup plain = read_setup_text(
      test::scene_text(
          {},
          "[[walls]]\nname = \"floor\"\nmaterial = \"glass\"\nshape = \"plane\"\n"
          "point = [0, 0, 0]\nnormal = [0, 0, 1]\n[domain]\nmin = [-1, -1, -1]\nmax = [1, 1, 1]\n"),
      "plain.toml");
  o.out_dir = scratch("plain");
  CHECK_THROWS_WITH(export_liggghts(plain, o), Contains("has no [feeder] table"));
  CHECK_THROWS_WITH(feeder_meshes(plain, 0.001, 32), Contains("has no [feeder] table"));
}

TEST_CASE("the scene's SJKR is LIGGGHTS's cohesion sjkr with its energy densities one to one",
          "[liggghts]") {
  std::string text = feeder_text("conveying", false);
  text.replace(text.find("cohesion = false\n"), 17, "cohesion = false\nsjkr = true\n");
  text.replace(text.find("cohesion = 5.0\n"), 15,
               "cohesion_energy_density = 300000\n"
               "[[contact.pairs]]\nmaterials = [\"powder\", \"steel\"]\n"
               "cohesion_energy_density = 150000\n");
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  const SceneSetup setup = read_setup_text(text, "export-sjkr.toml");
  REQUIRE(setup.scene.effects.sjkr);
  LiggghtsExportOptions o;
  o.out_dir = scratch("sjkr");
  const std::string deck = read_text(export_liggghts(setup, o).deck);
  CHECK_THAT(deck, Contains("pair_style gran model hertz tangential history cohesion sjkr "
                            "rolling_friction cdt\n"));
  CHECK_THAT(deck, Contains("fix walls all wall/gran model hertz tangential history cohesion "
                            "sjkr rolling_friction cdt"));
  // materials powder (1) and steel (2): 1-1, 1-2, 2-1, 2-2
  CHECK_THAT(deck, Contains("fix m6 all property/global cohesionEnergyDensity peratomtypepair 2 "
                            "300000 150000 150000 300000\n"));
  // JKR has no LIGGGHTS-PUBLIC counterpart: the deck says so and has no cohesion
  std::string jkr_text = feeder_text("conveying", false);
  jkr_text.replace(jkr_text.find("cohesion = false\n"), 17, "cohesion = false\njkr = true\n");
  const SceneSetup jkr = read_setup_text(jkr_text, "export-jkr.toml");
  o.out_dir = scratch("jkr");
  const LiggghtsExport rj = export_liggghts(jkr, o);
  const std::string deck_j = read_text(rj.deck);
  CHECK_THAT(deck_j, !Contains("sjkr"));
  bool said = false;
  for (const std::string& n : rj.notes) said = said || n.find("no JKR model") != std::string::npos;
  CHECK(said);
}

TEST_CASE("explicit particles and a fill's spread or spin are refused by the export by name",
          "[liggghts]") {
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  LiggghtsExportOptions o;
  o.out_dir = scratch("deck-refused");
  const std::string particle = "[[particles]]\ntype = \"particle\"\nposition = [-0.03, 0, 0.08]\n";
  const SceneSetup placed = read_setup_text(feeder_text("conveying", false) + particle, "placed.toml");
  CHECK_THROWS_WITH(export_liggghts(placed, o), Contains("places 1 particles itself ([[particles]])"));
  SceneSetup spread = feeder("conveying", false);
  spread.scene.fills.at(0).velocity_spread = 0.1;
  CHECK_THROWS_WITH(export_liggghts(spread, o), Contains("a velocity spread or spin is not exported"));
}

namespace {

// the reduced feeder filled from a sieve report: 3, 4 and 5 mm by mass
std::string mixture_feeder_text(const std::string& basis) {
  std::string text = feeder_text("conveying", false);
  const std::string one = "diameter = 0.004\n";
  REQUIRE(text.find(one) != std::string::npos);
  text.replace(text.find(one), one.size(),
               "size_distribution = { kind = \"discrete\", basis = \"" + basis +
                   "\", diameters = [0.003, 0.004, 0.005], fractions = [0.2, 0.5, 0.3] }\n");
  return text;
}

// the weights of the deck's `fix distribution0 ... N id w id w ...` line
std::vector<double> distribution_weights(const std::string& deck, const std::string& style,
                                         std::vector<std::string>& ids) {
  const std::string head = "fix distribution0 all " + style + " ";
  const auto at = deck.find(head);
  REQUIRE(at != std::string::npos);
  std::istringstream line(deck.substr(at + head.size(), deck.find('\n', at) - at - head.size()));
  long seed = 0;
  std::size_t n = 0;
  line >> seed >> n;
  std::vector<double> w(n);
  ids.assign(n, "");
  for (std::size_t k = 0; k < n; ++k) line >> ids[k] >> w[k];
  REQUIRE(!line.fail());
  return w;
}

}  // namespace

TEST_CASE("a mixture is exported as one particle template per size class with LIGGGHTS's fractions",
          "[liggghts]") {
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  for (const std::string basis : {"mass", "number"}) {
    CAPTURE(basis);
    const SceneSetup setup = read_setup_text(mixture_feeder_text(basis), "export-mixture.toml");
    REQUIRE(setup.scene.mixtures.size() == 1);
    const SizeMixture& m = setup.scene.mixtures[0];
    REQUIRE(m.classes.size() == 3);
    LiggghtsExportOptions o;
    o.out_dir = scratch("mixture-" + basis);
    const std::string deck = read_text(export_liggghts(setup, o).deck);
    // one template per class, at the class's radius, of the powder's atom type (1)
    for (int c = 0; c < 3; ++c) {
      std::ostringstream t;
      t << "fix template0_" << c << " all particletemplate/sphere ";
      CHECK_THAT(deck, Contains(t.str()));
      const auto at = deck.find(t.str());
      const std::string line = deck.substr(at, deck.find('\n', at) - at);
      CHECK_THAT(line, Contains(" atom_type 1 density constant 2500 radius constant " +
                                std::string(c == 0 ? "0.0015" : c == 1 ? "0.002" : "0.0025")));
    }
    CHECK_THAT(deck, !Contains("fix template0 all"));
    std::vector<std::string> ids;
    const std::vector<double> w = distribution_weights(
        deck, basis == "mass" ? "particledistribution/discrete/massbased"
                              : "particledistribution/discrete/numberbased",
        ids);
    REQUIRE(w.size() == 3);
    CHECK(ids == std::vector<std::string>{"template0_0", "template0_1", "template0_2"});
    // LIGGGHTS wants the weights to sum to 1 (it warns and normalises otherwise)
    CHECK(w[0] + w[1] + w[2] == Approx(1.0).margin(1e-9));
    // the sieve report's fractions as given, in the basis it gives them
    CHECK(w[0] == Approx(0.2).epsilon(1e-9));
    CHECK(w[1] == Approx(0.5).epsilon(1e-9));
    CHECK(w[2] == Approx(0.3).epsilon(1e-9));
    // and the insertion draws from that distribution
    CHECK_THAT(deck, Contains("distributiontemplate distribution0 nparticles 300"));
  }
}

TEST_CASE("LIGGGHTS runs an exported mixture's deck when it is installed", "[liggghts][peer]") {
  if (std::system("command -v liggghts >/dev/null 2>&1") != 0) {
    WARN("liggghts is not installed (setup.sh installs it): the deck was not run");
    return;
  }
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  std::string text = mixture_feeder_text("mass");
  text.replace(text.find("particles = 300\n"), 16, "particles = 60\n");
  const SceneSetup setup = read_setup_text(text, "export-mixture-run.toml");
  LiggghtsExportOptions o;
  o.out_dir = scratch("mixture-run");
  o.duration = 200 * setup.scene.dt;  // a few hundred steps turning
  const LiggghtsExport r = export_liggghts(setup, o);
  // the pour shortened to a few hundred steps, settling to one chunk (not
  // -screen none: LIGGGHTS 3.8 then crashes reading an STL mesh)
  const std::string cmd = "cd " + o.out_dir +
                          " && liggghts -in in.feeder -var fill_steps 300 -var settle_max_chunks 1 "
                          "-var settle_min_chunks 1 -var settle_chunk 100 -log log.liggghts "
                          "-echo none > screen.liggghts 2>&1";
  const int rc = std::system(cmd.c_str());
  const std::string log = read_text(o.out_dir + "/log.liggghts");
  const std::string screen = read_text(o.out_dir + "/screen.liggghts");
  INFO(screen.substr(screen.size() > 3000 ? screen.size() - 3000 : 0));
  CHECK(rc == 0);
  // LIGGGHTS read the three templates and their mass fractions
  CHECK_THAT(screen, Contains("distribution based on mass%"));
  CHECK_THAT(screen, Contains("template0_2: d=5.000000e-03 (max. bounding sphere) mass%=30.000000%"));
  CHECK_THAT(log, Contains("screwdem-export: conveying done"));
  CHECK_THAT(screen, !Contains("ERROR"));
  CHECK_THAT(log, Contains("for 200 steps with 60 atoms"));  // the turning, every particle in
}
