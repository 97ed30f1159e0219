// The accuracy report: exact on flat faces, errors where they belong (edges),
// sign errors found in a plate too thin for its voxels, screw regions put
// where the blade's features are, the same answer for any thread count, CSV,
// refusals, and the `screwdem sdf build|check` commands.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/design_file.h"
#include "core/error.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "geometry/mesh_distance.h"
#include "app/sdf_check.h"
#include "io/builtin_designs.h"
#include "level_set_support.h"
#include "screws/blade_mesh.h"
#include "screws/blade_profile.h"
#include "screws/design.h"

using namespace screwdem;

namespace {

std::string scratch(const std::string& name) {
  const std::string dir = std::string(SCREWDEM_BINARY_DIR) + "/test-sdf-check/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

// a 20 mm cube at 0.5 mm voxels, bands 3 mm out and 2 mm in
struct Cube {
  TriangleMesh mesh =
      test::box_mesh(Vec3(0.001, -0.002, 0.0005), Vec3(0.01, 0.01, 0.01), Mat3::Identity());
  LevelSetSettings settings = [] {
    LevelSetSettings s;
    s.voxel_size = 5e-4;
    s.exterior_band = 3e-3;
    s.interior_band = 2e-3;
    return s;
  }();
};

const SdfErrorStats& row(const std::vector<SdfErrorStats>& rows, const std::string& name) {
  for (const SdfErrorStats& r : rows)
    if (r.name == name) return r;
  FAIL("no row " << name);
  return rows.front();
}

SdfCheckOptions small_options() {
  SdfCheckOptions o;
  o.reach = 2e-3;
  o.points = 2000;
  o.repeats = 1;
  return o;
}

}  // namespace

TEST_CASE("a cube's faces read exactly, its edges carry the interpolation error", "[sdf_check]") {
  const Cube c;
  const LevelSetShape shape(LevelSet::from_mesh(c.mesh, c.settings));
  const MeshDistance exact(c.mesh);
  const SdfRegions regions = edge_regions(c.mesh, 20, 2e-3);
  REQUIRE(regions.names == std::vector<std::string>{"faces", "edges"});
  const SdfCheckReport r = check_sdf(shape, exact, regions, small_options());

  CHECK(r.voxel_size == 5e-4);
  CHECK(r.inner == Approx(-1e-3));  // the interior band less two voxels
  CHECK(r.reach == 2e-3);
  CHECK(r.triangles == 12);
  CHECK(r.active_voxels > 0);
  REQUIRE(r.regions.size() == 3);
  const SdfErrorStats& faces = row(r.regions, "faces");
  const SdfErrorStats& edges = row(r.regions, "edges");
  const SdfErrorStats& all = row(r.regions, "all");
  CHECK(faces.points == 2000);
  CHECK(edges.points == 2000);
  CHECK(all.points == 4000);
  CHECK(faces.outside_points > 500);
  CHECK(faces.outside_points < faces.points);
  // a face's distance is linear: trilinear interpolation is exact to float rounding
  CHECK(faces.distance_max < 1e-8);
  CHECK(faces.angle_max < 1e-3);
  // round the edges the field curves, and inside them it creases
  CHECK(edges.distance_max > 1e-6);
  CHECK(edges.distance_max < 0.5 * c.settings.voxel_size);
  CHECK(all.distance_max == std::max(faces.distance_max, edges.distance_max));
  CHECK(all.sign_errors == 0);
  CHECK(all.missed_contacts == 0);
  // shells: inside, then five out to the reach; every point in one of them
  REQUIRE(r.shells.size() == 6);
  std::size_t in_shells = 0;
  for (const SdfErrorStats& s : r.shells) in_shells += s.points;
  CHECK(in_shells == all.points);
  CHECK(r.shells.front().outside_points == 0);
  REQUIRE(r.region_shells.size() == 3);
  CHECK(r.region_shells[0].back().points + r.region_shells[1].back().points ==
        r.region_shells[2].back().points);
  CHECK(r.region_shells[2].back().points == r.shells.back().points);
  // and what a query costs
  CHECK(r.ns_one_thread > 0);
  CHECK(r.ns_all_threads > 0);
  CHECK(r.exact_ns_one_thread > 0);
}

TEST_CASE("the same seed gives the same points and errors on any number of threads",
          "[sdf_check]") {
  const Cube c;
  const LevelSetShape shape(LevelSet::from_mesh(c.mesh, c.settings));
  const MeshDistance exact(c.mesh);
  const SdfRegions regions = edge_regions(c.mesh, 20, 2e-3);
  SdfCheckOptions o = small_options();
  o.points = 500;
  o.threads = 1;
  const SdfCheckReport one = check_sdf(shape, exact, regions, o);
  o.threads = 3;
  const SdfCheckReport three = check_sdf(shape, exact, regions, o);
  CHECK(one.draws == three.draws);
  REQUIRE(three.regions.size() == one.regions.size());
  REQUIRE_FALSE(one.regions.empty());
  for (std::size_t k = 0; k < one.regions.size(); ++k) {
    CHECK(one.regions[k].points == three.regions[k].points);
    CHECK(one.regions[k].distance_mean == three.regions[k].distance_mean);
    CHECK(one.regions[k].distance_max == three.regions[k].distance_max);
    CHECK(one.regions[k].angle_p99 == three.regions[k].angle_p99);
  }
  o.seed = 2;
  CHECK(check_sdf(shape, exact, regions, o).regions[0].distance_mean !=
        one.regions[0].distance_mean);
}

TEST_CASE("a plate thinner than a voxel shows sign errors inside", "[sdf_check]") {
  // 0.3 mm thick at 0.5 mm voxels, from z = 0.1 to 0.4 mm: the interior
  // falls between the voxel centres at z = 0 and 0.5 mm
  const TriangleMesh plate =
      test::box_mesh(Vec3(0, 0, 0.25e-3), Vec3(0.01, 0.01, 0.15e-3), Mat3::Identity());
  LevelSetSettings s;
  s.voxel_size = 5e-4;
  s.exterior_band = 3e-3;
  s.interior_band = 1e-3;
  const LevelSetShape shape(LevelSet::from_mesh(plate, s));
  const MeshDistance exact(plate);
  SdfCheckOptions o = small_options();
  o.inner = -0.14e-3;
  o.sign_tolerance = 0.05;  // 25 um
  const SdfCheckReport r = check_sdf(shape, exact, edge_regions(plate, 20, 1e-3), o);
  const SdfErrorStats& inside = r.shells.front();
  INFO(inside.points << " points inside, " << inside.sign_errors << " read outside");
  CHECK(inside.points > 100);
  CHECK(inside.sign_errors > inside.points / 4);
  CHECK(row(r.regions, "all").sign_errors == inside.sign_errors);
  // deeper than the interior band there is nothing to sample
  o.inner = -1.5e-3;
  CHECK_THROWS_WITH(check_sdf(shape, exact, edge_regions(plate, 20, 1e-3), o),
                    Catch::Contains("the inner limit 1.5 mm is deeper than the level set holds "
                                    "distances (its interior band, 1 mm)"));
}

TEST_CASE("screw regions follow the blade: faces, rim, root, ends and steps", "[sdf_check]") {
  const ScrewDesign a = design_by_name_or_file("A");
  const ScrewDesign b = design_by_name_or_file("B");
  const SdfRegions ra = screw_blade_regions(a, 0.5e-3);
  const SdfRegions rb = screw_blade_regions(b, 0.5e-3);
  CHECK(ra.names == std::vector<std::string>{"faces", "rim", "root", "ends"});
  CHECK(rb.names == std::vector<std::string>{"faces", "rim", "root", "ends", "steps"});

  // closest points on the blade of A, one turn in
  const BladeProfile blade = blade_profiles(a).front();
  const double phi = 2 * M_PI + 1.0, theta = blade.body_angle(phi);
  const double face = blade.axial(phi) + 0.5 * a.blade_thickness;
  auto at = [&](const SdfRegions& r, double radius, double theta_c, double s) {
    MeshClosest m;
    m.point = a.point(radius, theta_c, s);
    m.distance = 1e-3;
    const Vec3 p = a.point(std::max(radius, 0.008), theta_c, s + 1e-3);
    return r.names[std::size_t(r.classify(p, m))];
  };
  CHECK(at(ra, 0.012, theta, face) == "faces");
  CHECK(at(ra, 0.019, theta, face - 1e-3) == "rim");
  CHECK(at(ra, 0.0188, theta, face) == "rim");
  CHECK(at(ra, 0.0062, theta, face) == "root");
  // the first end face: radial at the blade's first angle
  const double start_theta = blade.body_angle(0), start_s = blade.axial(0);
  CHECK(at(ra, 0.012, start_theta, start_s) == "ends");
  // a point inside the exact shaft is left out
  MeshClosest m;
  m.point = a.point(0.012, theta, face);
  CHECK(ra.classify(a.point(0.005, theta, face), m) == -1);

  // B steps from 19 to 9 mm at theta = 180 degrees of every turn
  const BladeProfile bb = blade_profiles(b).front();
  const auto steps = bb.steps();
  REQUIRE(!steps.empty());
  const double step = steps[steps.size() / 2];
  MeshClosest ms;
  ms.point = b.point(0.014, bb.body_angle(step), bb.axial(step));
  CHECK(rb.names[std::size_t(rb.classify(b.point(0.014, bb.body_angle(step) + 0.1, bb.axial(step)),
                                         ms))] == "steps");
}

TEST_CASE("a short screw blade: contacts read within a fraction of a voxel everywhere",
          "[sdf_check]") {
  // one turn of A's blade on a 40 mm shaft: the regions of the real blade, small grid
  const ScrewDesign d = read_design_text(
      "name = \"A-turn\"\nstart = -0.020\nlength = 0.040\n"
      "[blade]\nstart = -0.019\nturns = 1\n[[blade.pitches]]\nradius = 0.019\n",
      "A-turn.toml");
  const TriangleMesh blade = generate_blade_mesh(d).mesh;
  LevelSetSettings s;
  s.voxel_size = 2.5e-4;
  s.exterior_band = 1.1 * 2.44e-3 + 3 * s.voxel_size;
  s.interior_band = 1e-3;
  const LevelSetShape shape(LevelSet::from_mesh(blade, s));
  const MeshDistance exact(blade);
  SdfCheckOptions o;
  o.points = 1000;
  o.repeats = 1;
  const SdfCheckReport r = check_sdf(shape, exact, screw_blade_regions(d, 0.5e-3), o);
  REQUIRE(r.regions.size() == 5);
  for (const SdfErrorStats& region : r.regions) {
    INFO(region.name << ": " << region.points << " points");
    CHECK(region.points >= 1000);
    CHECK(region.missed_contacts == 0);
  }
  // where sphere centres in contact sit, every region reads within 5 % of a voxel
  for (const auto& cells : r.region_shells) {
    const SdfErrorStats& contact = cells.back();
    INFO(contact.name << ": max error " << contact.distance_max * 1e6 << " um, "
                      << contact.angle_max << " deg");
    CHECK(contact.points > 50);
    CHECK(contact.distance_max < 0.05 * s.voxel_size);
    CHECK(contact.angle_max < 10.0);
    CHECK(contact.sign_errors == 0);
  }
}

TEST_CASE("the report prints and writes CSV, bad options are refused", "[sdf_check]") {
  const Cube c;
  const LevelSetShape shape(LevelSet::from_mesh(c.mesh, c.settings));
  const MeshDistance exact(c.mesh);
  const SdfRegions regions = edge_regions(c.mesh, 20, 2e-3);
  SdfCheckOptions o = small_options();
  o.points = 200;
  const SdfCheckReport r = check_sdf(shape, exact, regions, o);

  std::ostringstream text;
  print_sdf_report(r, text);
  CHECK(text.str().find("faces") != std::string::npos);
  CHECK(text.str().find("where contacts read it") != std::string::npos);
  CHECK(text.str().find("ns on 1 thread") != std::string::npos);

  const std::string csv = scratch("csv") + "/cube.csv";
  write_sdf_csv(r, csv);
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  CHECK(header.rfind("kind,name,points,", 0) == 0);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  CHECK(rows == 3 + 6 + 3 * 6);
  CHECK_THROWS_WITH(write_sdf_csv(r, scratch("csv") + "/no/such/folder/x.csv"),
                    Catch::Contains("/no/such/folder/x.csv: cannot write") &&
                        Catch::Contains("No such file or directory"));

  SdfCheckOptions bad = o;
  bad.reach = 3e-3;  // the band holds 3 mm, less two voxels of stencil
  CHECK_THROWS_WITH(check_sdf(shape, exact, regions, bad),
                    Catch::Contains("beyond the level set's reach limit"));
  bad = o;
  bad.shell_edges = {0.0, 1e-3, 0.5e-3};
  CHECK_THROWS_WITH(check_sdf(shape, exact, regions, bad), Catch::Contains("shell edges"));
  CHECK_THROWS_WITH(edge_regions(c.mesh, 20, 0), Catch::Contains("margin"));
}

TEST_CASE("screwdem sdf build writes a .vdb that sdf check reads", "[sdf_check]") {
  const std::string dir = scratch("cli");
  const std::string cube = std::string(SCREWDEM_SOURCE_DIR) + "/data/meshes/cube_10mm.stl";
  const std::string vdb = dir + "/cube.vdb", csv = dir + "/cube.csv", log = dir + "/log.txt";
  const std::string cli = SCREWDEM_CLI;
  REQUIRE(
      std::system((cli + " sdf build " + cube + " --units mm --voxel 0.5mm --band 3mm,1mm --out " +
                   vdb + " > " + log + " 2>&1")
                      .c_str()) == 0);
  const LevelSet ls = LevelSet::load(vdb);
  CHECK(ls.settings().voxel_size == Approx(5e-4));
  CHECK(ls.settings().exterior_band == Approx(3e-3));
  CHECK(ls.settings().interior_band == Approx(1e-3));

  REQUIRE(std::system((cli + " sdf check " + cube + " --units mm --vdb " + vdb +
                       " --reach 2mm --points 300 --repeats 1 --csv " + csv + " > " + log + " 2>&1")
                          .c_str()) == 0);
  std::ifstream text(log);
  const std::string out((std::istreambuf_iterator<char>(text)), std::istreambuf_iterator<char>());
  CHECK(out.find("edges") != std::string::npos);
  CHECK(std::filesystem::exists(csv));

  // a bad length is refused with the option named
  CHECK(std::system(
            (cli + " sdf build " + cube + " --voxel 0.5parsec --out " + vdb + " > " + log + " 2>&1")
                .c_str()) != 0);
  std::ifstream bad(log);
  const std::string err((std::istreambuf_iterator<char>(bad)), std::istreambuf_iterator<char>());
  CHECK(err.find("--voxel: unknown unit 'parsec'") != std::string::npos);
}
