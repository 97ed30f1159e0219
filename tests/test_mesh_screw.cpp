// A screw given as a mesh file in the feeder: measured from its triangles
// (tips, shaft, pitch), refused with the clearance or the mesh problem it
// has, one wall part per closed shell, conveying like the generated screw,
// pressing the bed into the same box forces, and drawn as read in the output.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "dem/simulation.h"
#include "feeder/feeder_walls.h"
#include "feeder/flowrate.h"
#include "feeder/measurements.h"
#include "feeder/mesh_screw.h"
#include "io/hdf5_file.h"
#include "io/mesh_io.h"
#include "io/run_output.h"
#include "io/scene_file.h"
#include "mesh_shapes.h"
#include "feeder_support.h"
#include "screws/blade_mesh.h"
#include "screws/blade_profile.h"
#include "sweep_support.h"

using namespace screwdem;
using namespace screwdem::test;

namespace {

// the small feeder of test_feeder.cpp with the screw line given
std::string scene_text(const std::string& screw) {
  return "[scene]\nname = \"mesh-screw-test\"\nthreads = 2\n"
         "[effects]\ncohesion = true\n"
         "[[materials]]\nname = \"powder\"\n[[materials]]\nname = \"steel\"\n"
         "[contact]\ncohesion = 5.0\n"
         "[[particle_types]]\nname = \"particle\"\nmaterial = \"powder\"\ndiameter = 0.004\n"
         "[feeder]\nbin_length = 0.072\nbin_width = 0.050\nbin_height = 0.060\n"
         "casing_length = 0.072\nwall_material = \"steel\"\nvoxel_size = 0.0004\n"
         "facets_per_turn = 64\nparticles = 1000\npour_depth = 0.025\nrefill = true\nrpm = 600\n" +
         screw +
         "\n[settle]\nmin_time = 0.05\nmax_time = 0.4\n[run]\nduration = 0.6\n";
}

fs::path folder() {
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  const fs::path d = fs::path(SCREWDEM_BINARY_DIR) / "test-mesh-screw";
  fs::create_directories(d);
  return d;
}

SceneSetup setup_with(const std::string& screw) {
  return read_setup_text(scene_text(screw), (folder() / "scene.toml").string());
}

// a design as the small feeder fits it, from x = 0 along +x: blade and
// shaft as two shells, or as the one fused shell of `screw generate`
TriangleMesh fitted(const std::string& design, bool shells, int facets_per_turn = 64) {
  ScrewDesign d = setup_with("screw = \"" + design + "\"").feeder.design;
  d.origin = Vec3(0.072, 0, 0);
  MeshResolution res;
  res.facets_per_turn = facets_per_turn;
  if (!shells) return generate_screw_mesh(d, res).mesh;
  ScrewMesh blade = generate_blade_mesh(d, res);
  const TriangleMesh shaft = generate_shaft_mesh(d, blade.shaft_angles, res);
  return merge_shells({blade.mesh, shaft});
}

// written whole, then renamed into place: ctest runs several of these
// cases at once, and they write the same files (a-shells.stl); written in
// place, a case once read another's half-written file
std::string written(const TriangleMesh& mesh, const std::string& name) {
  const fs::path p = folder() / name;
  const fs::path part = folder() / (name + "." + std::to_string(getpid()) + ".part.stl");
  write_mesh(mesh, part.string(), MeshFormat::stl_binary);
  fs::rename(part, p);
  return p.string();
}

}  // namespace

TEST_CASE("a mesh screw is measured from its triangles like the design it was made of",
          "[mesh_screw]") {
  for (const std::string name : {"A", "B"}) {
    const SceneSetup design = setup_with("screw = \"" + name + "\"");
    written(fitted(name, true), name + "-shells.stl");
    const SceneSetup mesh = setup_with("screw = \"" + name + "-shells.stl\"");
    const Feeder& f = mesh.feeder;
    REQUIRE(f.mesh_geometry);
    const MeshScrewGeometry& g = *f.mesh_geometry;
    const ScrewDesign& a = design.feeder.design;
    INFO("screw " << name);
    CHECK(g.flights == a.flights);
    CHECK(g.handedness == a.handedness);
    // to the mesh's error at 64 facets a turn (measured: the pitch exact, the
    // shaft -0.09 %, the area per pitch -0.17 %, the tips 2.6e-5 m against
    // a chord's sag of 2.3e-5 m)
    CHECK(g.pitch == Approx(pitch_at(a, 0)).epsilon(1e-9));
    CHECK(g.shaft_radius == Approx(a.shaft_radius()).epsilon(0.002));
    CHECK(f.blade_area_per_pitch == Approx(design.feeder.blade_area_per_pitch).epsilon(0.004));
    CHECK(f.rpm == design.feeder.rpm);  // turned the way that conveys toward the outlet
    CHECK(f.swept_throughput == Approx(design.feeder.swept_throughput).epsilon(0.004));
    // two shells, two parts of the screw body
    CHECK(mesh.scene.bodies[f.screw_body].parts.size() == 2);
    // the tip radius at each angle as the design's blade profile gives it
    // (B's blade changes height within each pitch), away from its steps
    const std::vector<BladeProfile> blades = blade_profiles(a);
    int compared = 0;
    for (double theta = 0.1; theta < 6.2; theta += 0.37)
      for (double x : {-0.05, -0.036, 0.02}) {
        const BladeCrossing c = nearest_blade_crossing(blades, theta, x);
        const double step = 2 * M_PI / 360;  // the sampled angles' spacing
        if (nearest_blade_crossing(blades, theta + step, x).radius != c.radius ||
            nearest_blade_crossing(blades, theta - step, x).radius != c.radius)
          continue;
        INFO("theta " << theta << " x " << x);
        CHECK(g.tip_radius(theta, x) == Approx(c.radius).margin(5e-5));
        ++compared;
      }
    CHECK(compared > 30);
  }
}

TEST_CASE("a mesh screw that does not surround the axis is refused with the axis check",
          "[mesh_screw]") {
  // a bar beside the axis, as a file in the wrong axes or units puts it
  written(box_mesh(Vec3(0.0, 0.004, -0.002), Vec3(0.1, 0.012, 0.002)), "beside.stl");
  CHECK_THROWS_WITH(setup_with("screw = \"beside.stl\""),
                    Catch::Contains("feeder.screw") && Catch::Contains("does not surround") &&
                        Catch::Contains("screw_axis and screw_origin"));
}

TEST_CASE("a mesh screw wider than the casing is refused with its clearance", "[mesh_screw]") {
  // a shaft of radius 21 mm in a casing of radius 20 mm
  written(cylinder_mesh(0.021, 0.0, 0.1, 64), "wide.stl");
  CHECK_THROWS_WITH(setup_with("screw = \"wide.stl\""),
                    Catch::Contains("feeder.screw") && Catch::Contains("reaches 21.000 mm") &&
                        Catch::Contains("casing radius 20.000 mm") &&
                        Catch::Contains("clearance -1.000 mm") &&
                        Catch::Contains("does not fit the casing"));
  // the same in mm, placed 10 mm behind the back wall
  written(cylinder_mesh(6.0, 0.0, 100.0, 64), "long.stl");
  CHECK_THROWS_WITH(
      setup_with("screw = \"long.stl\"\nscrew_units = \"mm\"\nscrew_origin = [10.0, 0.0, 0.0]"),
      Catch::Contains("the screw runs from x = -82.000 mm") && Catch::Contains("clearance -10.000 mm"));
}

TEST_CASE("a bad mesh screw is refused with the mesh check's messages", "[mesh_screw]") {
  TriangleMesh open = cylinder_mesh(0.006, 0.0, 0.1, 32);
  open.triangles.pop_back();
  written(open, "open.stl");
  CHECK_THROWS_WITH(setup_with("screw = \"open.stl\""),
                    Catch::Contains("feeder.screw") && Catch::Contains("cannot become a screw") &&
                        Catch::Contains("shell 1 of 1") && Catch::Contains("boundary edge"));
  // a closed shaft with no blade: nothing to convey with
  written(cylinder_mesh(0.006, 0.0, 0.1, 32), "bare.stl");
  CHECK_THROWS_WITH(setup_with("screw = \"bare.stl\""),
                    Catch::Contains("scene.toml:") && Catch::Contains(": feeder.screw: ") &&
                        Catch::Contains("no blade found"));
}

TEST_CASE("a particle in the corner of a two-shell mesh screw touches blade and shaft",
          "[mesh_screw]") {
  written(fitted("A", true), "a-shells.stl");
  written(fitted("A", false), "a-fused.stl");
  for (const bool shells : {true, false}) {
    const SceneSetup s = setup_with(shells ? "screw = \"a-shells.stl\"" : "screw = \"a-fused.stl\"");
    const Body& screw = s.scene.bodies[s.feeder.screw_body];
    const MeshScrewGeometry& g = *s.feeder.mesh_geometry;
    // at body angle 0 (+y), just past the face of the blade crossing nearest x = -0.036
    const MeshBladeCrossing* c = &g.crossings[0].front();
    for (const MeshBladeCrossing& k : g.crossings[0])
      if (std::abs(k.axial + 0.036) < std::abs(c->axial + 0.036)) c = &k;
    const double r = 0.002, half_thickness = 0.001;
    const Vec3 p(c->axial + half_thickness + 0.8 * r, g.shaft_radius + 0.8 * r, 0.0);
    BodyPose pose;
    int touching = 0;
    for (const auto& part : screw.parts) {
      WallSample w;
      if (query_wall(screw, pose, *part, p, r, w) && w.distance < r) ++touching;
    }
    INFO((shells ? "two shells" : "one fused shell"));
    CHECK(screw.parts.size() == (shells ? 2u : 1u));
    CHECK(touching == (shells ? 2 : 1));
  }
}

TEST_CASE("a mesh screw conveys like the generated screw in the feeder", "[mesh_screw][slow]") {
  written(fitted("A", true), "a-shells.stl");
  const SceneSetup design = setup_with("screw = \"A\"");
  const SceneSetup mesh = setup_with("screw = \"a-shells.stl\"");
  const State bed = settled_bed(design);
  const FlowAnalysis a = run_from(design, bed);
  const FlowAnalysis m = run_from(mesh, bed);
  INFO("generated " << a.mean_particles_per_s << " particles/s, mesh " << m.mean_particles_per_s);
  // it conveys toward the outlet (discharges there) and keeps flowing
  CHECK(m.mean_particles_per_s > 0);
  CHECK(m.regime == "continuous");
  // within the run-to-run noise of this small feeder (docs/geometry.md)
  CHECK(m.mean_particles_per_s == Approx(a.mean_particles_per_s).epsilon(0.15));
}

TEST_CASE("screwdem range gives the working range of an STL screw", "[mesh_screw][range]") {
  const fs::path dir = tiny_sweep_dir("range-mesh");
  // screw A as the tiny feeder fits it, blade and shaft as two shells
  const std::vector<std::string> generate = {
      SCREWDEM_CLI, "screw", "generate", "A", "--feeder", (dir / "tiny-feeder.toml").string(),
      "--shells", "--facets-per-turn", "64", "--out", (dir / "mine.stl").string()};
  REQUIRE(wait_command(start_command(generate, dir / "generate.log"), 60) == 0);
  const fs::path out = dir / "out";
  const std::vector<std::string> range = {
      SCREWDEM_CLI, "range",      (dir / "mine.stl").string(), "--base", (dir / "tiny-feeder.toml").string(),
      "--low",      "0",          "--high",     "40",     "--resolution", "40",
      "--duration", "0.2",        "--jobs",     "2",      "--threads",    "1",
      "--quiet",    "--no-confirm", "--out",    out.string(),
      "--set",      "measure.arch_time=0.1",    "--set",  "measure.steady_after=0.05"};
  REQUIRE(wait_command(start_command(range, dir / "range.log"), 300) == 0);
  const std::string log = slurp(dir / "range.log");
  INFO(log);
  CHECK_THAT(log, Catch::Contains("mine.stl at 600 rpm: "));
  CHECK_THAT(log, Catch::Contains("k =     0 |mg|"));
  CHECK_THAT(log, Catch::Contains("k =    40 |mg|"));
  // the probes turned the mesh screw
  const std::string scene = slurp(out / "cases" / "cohesion=0" / "scene.toml");
  CHECK_THAT(scene, Catch::Contains("mine.stl"));
  CHECK_THAT(slurp(out / "range.json"), Catch::Contains("\"done\": true"));
}

TEST_CASE("the wall meshes of a feeder with a mesh screw hold the screw as read", "[mesh_screw]") {
  written(fitted("A", true), "a-shells.stl");
  const SceneSetup s = setup_with("screw = \"a-shells.stl\"");
  const TriangleMesh read = merge_shells(s.feeder.spec.mesh_screw.shells);
  int screws = 0;
  for (const ExportedMesh& m : feeder_wall_meshes(s.feeder, 0.002, 64))
    if (m.name == "screw") {
      ++screws;
      CHECK(m.body == s.feeder.screw_body);
      CHECK(m.mesh.triangles == read.triangles);
      CHECK(m.mesh.vertices == read.vertices);
      // in the feeder's frame: from the back wall to the outlet
      CHECK(m.mesh.vertices.front().x() >= -0.072);
    }
  CHECK(screws == 1);
}

TEST_CASE("the output draws a mesh screw as read and turns it with the body", "[mesh_screw][run_output]") {
  written(fitted("A", true), "a-shells.stl");
  const SceneSetup s = setup_with("screw = \"a-shells.stl\"");
  const Scene& scene = s.scene;
  const TriangleMesh read = merge_shells(s.feeder.spec.mesh_screw.shells);
  std::vector<SnapshotWall> walls;
  for (ExportedMesh& m : feeder_wall_meshes(s.feeder, 0.002, 64)) {
    const Motion& motion = scene.bodies.at(static_cast<std::size_t>(m.body)).motion;
    walls.push_back({m.name, m.body, motion.moving(), motion.axis_origin, std::move(m.mesh)});
  }
  const fs::path dir = folder() / "output";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Body& screw = scene.bodies.at(static_cast<std::size_t>(s.feeder.screw_body));
  const double angle = 1.1;
  {
    RunOutput out((dir / "m.h5").string(), (dir / "m.xmf").string(), scene, {{"time", "s", ""}},
                  walls);
    State state;
    for (const Body& b : scene.bodies) state.poses.push_back(BodyPose::of(b.motion, 0.0, 0.0));
    out.write_snapshot(state);
    state.poses[static_cast<std::size_t>(s.feeder.screw_body)] =
        BodyPose::of(screw.motion, angle, screw.motion.speed);
    state.time = 0.01;
    out.write_snapshot(state);
  }
  // the reference: the mesh as read, turned by the angle about the body's axis
  const Mat3 r = Eigen::AngleAxisd(angle, screw.motion.axis_direction.normalized()).toRotationMatrix();
  const Vec3 o = screw.motion.axis_origin;
  h5::Handle file = h5::open_file((dir / "m.h5").string());
  const std::vector<double> at_start = h5::read_doubles(file.id(), "/walls/screw/vertices");
  const std::vector<double> turned = h5::read_doubles(file.id(), "/frames/0/1/screw");
  REQUIRE(at_start.size() == 3 * read.vertices.size());
  REQUIRE(turned.size() == 3 * read.vertices.size());
  double off_start = 0, off_turned = 0;
  for (std::size_t i = 0; i < read.vertices.size(); ++i) {
    const Vec3 expected = o + r * (read.vertices[i] - o);
    for (int c = 0; c < 3; ++c) {
      off_start = std::max(off_start, std::abs(at_start[3 * i + c] - read.vertices[i][c]));
      off_turned = std::max(off_turned, std::abs(turned[3 * i + c] - expected[c]));
    }
  }
  CHECK(off_start < 1e-7);  // float32 of coordinates below 0.1 m
  CHECK(off_turned < 1e-7);
  const std::vector<std::uint32_t> tri = h5::read_u32(file.id(), "/walls/screw/triangles");
  REQUIRE(tri.size() == 3 * read.triangles.size());
  bool same = true;
  for (std::size_t t = 0; t < read.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) same = same && tri[3 * t + k] == read.triangles[t][k];
  CHECK(same);
}

TEST_CASE("a mesh screw's run measures box forces as the generated screw's", "[mesh_screw][measure]") {
  written(fitted("A", true), "a-shells.stl");
  const SceneSetup design = setup_with("screw = \"A\"");
  const SceneSetup mesh = setup_with("screw = \"a-shells.stl\"");
  const State bed = settled_bed(design);
  // the trough over the turning blade, and the bed above the slot
  MeasureSpec spec;
  const double rc = design.feeder.dimensions.casing_radius;
  spec.boxes = {{"trough", Aabb::from(Vec3(-0.072, -rc, -rc), Vec3(0.0, rc, 0.0))},
                {"bed", Aabb::from(Vec3(-0.072, -0.025, 0.0), Vec3(0.0, 0.025, 0.02))}};
  const auto mean_box_forces = [&](const SceneSetup& setup) {
    Measurements m(setup.scene, spec, screw_context(setup.feeder));
    REQUIRE(m.where().box_forces.size() == 2);
    CHECK(m.columns()[m.where().box_forces[0]].name == "force_trough");
    CHECK(m.columns()[m.where().box_forces[1]].name == "force_bed");
    Simulation sim(setup.scene, bed, 2);
    const double end = sim.state().time + 0.1;
    std::vector<double> sum(2, 0.0);
    int samples = 0;
    while (sim.state().time < end) {
      for (int k = 0; k < 50; ++k) sim.step();
      std::vector<double> values;
      m.sample(sim.state(), values);
      for (int b = 0; b < 2; ++b) sum[b] += values[m.where().box_forces[b]];
      ++samples;
    }
    for (double& v : sum) v /= samples;
    return sum;
  };
  // means over the first turn (0.1 s at 600 rpm)
  const std::vector<double> a = mean_box_forces(design), b = mean_box_forces(mesh);
  for (int k = 0; k < 2; ++k) {
    INFO((k == 0 ? "trough" : "bed") << ": generated " << a[k] << " |mg|, mesh " << b[k] << " |mg|");
    // the bed presses on itself over and around the blade
    CHECK(a[k] > 100);
    CHECK(b[k] > 100);
  }
  // the trough, pressed by the blade, agrees closely (0.7 % when written);
  // the bed's sum swings between samples by more than its mean as its
  // contacts unload, and two runs' means over a turn differ by 16 to 23 %
  // (the same two runs over their second and third turns): 25 %
  CHECK(b[0] == Approx(a[0]).epsilon(0.10));
  CHECK(b[1] == Approx(a[1]).epsilon(0.25));
}
