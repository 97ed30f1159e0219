// The screw feeder end to end: particles conserved and kept inside the
// geometry, the flowrate below the swept throughput and rising with speed,
// and a stable arch at high cohesion.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <string>

#include "feeder/flowrate.h"
#include "core/random.h"
#include "dem/neighbours.h"
#include "dem/simulation.h"
#include "dem/sources.h"
#include "io/scene_file.h"
#include "support.h"
#include "feeder_support.h"

using namespace screwdem;

namespace {

// a small feeder: the study's screw, casing and particles, a bin of two
// pitches, 1000 particles, a coarse blade level set so the tests are quick
std::string feeder_text(double rpm, double cohesion, bool refill, double floor_height = 0.0) {
  return "[scene]\nname = \"feeder-test\"\nthreads = 2\n"
         "[effects]\ncohesion = " +
         std::string(cohesion > 0 ? "true" : "false") +
         "\n"
         "[[materials]]\nname = \"powder\"\n"
         "[[materials]]\nname = \"steel\"\n"
         "[contact]\ncohesion = " +
         std::to_string(cohesion) +
         "\n"
         "[[particle_types]]\nname = \"particle\"\nmaterial = \"powder\"\ndiameter = 0.004\n"
         "[feeder]\nbin_length = 0.072\nbin_width = 0.050\nbin_height = 0.060\n"
         "casing_length = 0.072\nwall_material = \"steel\"\nscrew = \"A\"\nvoxel_size = 0.0004\n"
         "facets_per_turn = 64\nparticles = 1000\npour_depth = 0.025\n"
         "floor_height = " +
         std::to_string(floor_height) +
         "\n"
         "refill = " +
         std::string(refill ? "true" : "false") + "\nrpm = " + std::to_string(rpm) +
         "\n"
         "[settle]\nmin_time = 0.05\nmax_time = 0.4\n"
         "[run]\nduration = 0.6\n";
}

SceneSetup feeder(double rpm, double cohesion, bool refill, double floor_height = 0.0) {
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  return read_setup_text(feeder_text(rpm, cohesion, refill, floor_height), "feeder-test.toml");
}

// is p inside the feeder's hollow: bin, trough, casing, or past the outlet
bool inside_feeder(const Feeder& feeder, const Vec3& p, double r) {
  const FeederDimensions& f = feeder.dimensions;
  const double slack = 0.1 * r;
  const bool in_bin = p.x() > -f.bin_length - slack && p.x() < slack &&
                      std::abs(p.y()) < f.bin_width / 2 + slack && p.z() > f.floor_height - slack &&
                      p.z() < f.bin_height + slack;
  const bool in_tube =
      p.x() > -f.bin_length - slack && std::hypot(p.y(), p.z()) < f.casing_radius + slack;
  const bool out = p.x() >= f.casing_length;
  return in_bin || in_tube || out;
}

}  // namespace

TEST_CASE("a rebuild lists the same wall parts with the cells' part lists as without",
          "[feeder][neighbours]") {
  const SceneSetup setup = feeder(600, 5, false);
  const Scene& scene = setup.scene;
  // particles anywhere in the domain, against every wall and the blade, and
  // a few just outside it, which fall back to testing every part
  State state;
  Random rng(11);
  const Vec3 outside = Vec3::Constant(0.001);
  for (int k = 0; k < 4000; ++k) {
    const bool out = k % 200 == 0;
    add_particle(scene, state, 0,
                 out ? rng.uniform(scene.domain.lo - outside, scene.domain.hi + outside)
                     : rng.uniform(scene.domain.lo, scene.domain.hi),
                 Vec3::Zero());
  }
  const double cell = 2 * scene.max_radius + list_margin(scene);
  CellGrid every_part(scene.domain, cell), by_cell(scene.domain, cell);
  tag_wall_parts(scene, by_cell);
  REQUIRE(by_cell.tagged());
  REQUIRE_FALSE(every_part.tagged());
  // the lists must prune: far fewer tags than cells times parts
  std::size_t tags = 0;
  for (std::uint32_t c = 0; c < by_cell.cell_count(); ++c) tags += by_cell.tags_end(c) - by_cell.tags_begin(c);
  CHECK(tags < by_cell.cell_count() * scene.wall_parts.size() / 2);
  State a = state, b = state;
  REQUIRE(update_neighbours(scene, a, every_part, 1));
  REQUIRE(update_neighbours(scene, b, by_cell, 2));
  CHECK(a.walls.part.size() > 1000);
  CHECK(a.walls.offset == b.walls.offset);
  CHECK(a.walls.part == b.walls.part);
  CHECK(a.particles.id == b.particles.id);
}

TEST_CASE("the feeder conserves particles and keeps them inside its walls", "[feeder]") {
  const SceneSetup setup = feeder(600, 5.0, true);
  const Scene& scene = setup.scene;
  Simulation sim(scene);
  std::size_t checked = 0;
  double max_overlap = 0;  // of any particle with any wall part, / r
  while (!sim.done()) {
    sim.step();
    const State& s = sim.state();
    // inserted = in the domain + discharged + lost, every step; nothing lost
    REQUIRE(s.ledger.inserted == s.particles.size() + s.ledger.discharged + s.ledger.lost);
    REQUIRE(s.ledger.lost == 0);
    if (s.step % 200 != 0) continue;
    // no particle deep in a wall, none outside the geometry
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
      const Vec3& x = s.particles.position[i];
      const double r = s.particles.radius[i];
      INFO("particle " << s.particles.id[i] << " at " << x.transpose() << " m, moving at "
                       << s.particles.velocity[i].transpose() << " m/s, step " << s.step);
      REQUIRE(inside_feeder(setup.feeder, x, r));
      for (const WallPart& wp : scene.wall_parts) {
        const Body& body = scene.bodies[wp.body];
        WallSample w;
        if (query_wall(body, s.poses[wp.body], *body.parts[wp.part], x, r, w)) {
          INFO("particle " << s.particles.id[i] << " at " << x.transpose() << " and " << body.name
                           << " part " << body.part_names[wp.part] << " at step " << s.step);
          // the centre never behind a wall; overlaps stay bounded: a particle
          // that the blade squeezes against the casing's entry rim (the 1 mm
          // blade clearance is a quarter of a diameter) may overlap ~20 % of r
          REQUIRE(w.distance > 0.0);
          REQUIRE(r - w.distance < 0.5 * r);
          max_overlap = std::max(max_overlap, (r - w.distance) / r);
        }
      }
      ++checked;
    }
  }
  INFO("largest wall overlap " << max_overlap << " r");
  CHECK(checked > 10000);
  CHECK(sim.state().ledger.discharged > 100);  // and it conveys toward the outlet
}

TEST_CASE("without cohesion the flowrate rises with speed and stays below the swept throughput",
          "[feeder][slow]") {
  const SceneSetup base = feeder(600, 0.0, true);
  const State bed = settled_bed(base);
  double last = 0;
  for (double rpm : {300.0, 600.0, 900.0}) {
    const SceneSetup setup = feeder(rpm, 0.0, true);
    // the bound itself, Q = (pi/4)(D^2 - d^2) p N phi over a particle's
    // volume (paper-model.md): screw A, D = 38 mm, d = 12 mm, p = 36 mm,
    // phi = 0.55, d_p = 4 mm, about 603 particles a revolution
    const double per_turn = M_PI / 4 * (0.038 * 0.038 - 0.012 * 0.012) * 0.036 * 0.55 /
                            (M_PI / 6 * 0.004 * 0.004 * 0.004);
    CHECK(setup.feeder.swept_throughput == Approx(per_turn * rpm / 60).epsilon(1e-6));
    const FlowAnalysis flow = run_from(setup, bed);
    INFO(rpm << " rpm: " << flow.mean_particles_per_s << " particles/s, swept "
             << setup.feeder.swept_throughput << ", " << flow.regime);
    CHECK(flow.mean_particles_per_s > 1.1 * last);
    CHECK(flow.mean_particles_per_s < setup.feeder.swept_throughput);
    CHECK(flow.regime != "stable arch");
    last = flow.mean_particles_per_s;
  }
}

TEST_CASE("with cohesion high enough the flow stops and the regime says stable arch",
          "[feeder][slow]") {
  // the screw below the floor in a U trough; no refill falling on the arch
  const SceneSetup setup = feeder(600, 2000.0, false, 0.02);
  State end;
  const FlowAnalysis flow = run_from(setup, settled_bed(setup), &end);
  INFO(flow.reason << "; " << end.ledger.discharged << " of " << end.ledger.inserted
                   << " particles discharged, " << end.ledger.lost << " lost");
  CHECK(flow.regime == "stable arch");
  // stopped with the bin full, not emptied: a bin that ran empty also ends
  // with no discharge, and the regime alone cannot tell the two apart
  REQUIRE(end.ledger.inserted == 1000);
  CHECK(end.ledger.discharged < 50);
  CHECK(end.ledger.lost == 0);  // the trough closed where it meets the tube
  // and the same bin without cohesion flows: the arch is the cohesion's
  // doing, not the geometry's (a screw that cannot reach the powder, or
  // turns it back into the bin, stops both)
  const SceneSetup dry = feeder(600, 0.0, false, 0.02);
  Simulation sim(dry.scene, settled_bed(dry), 2);
  const double start = sim.state().time;
  while (sim.state().time < start + 0.4) sim.step();
  INFO("without cohesion: " << sim.state().ledger.discharged << " discharged in 0.4 s, "
                             << sim.state().ledger.lost << " lost");
  CHECK(sim.state().ledger.discharged > 200);
  CHECK(sim.state().ledger.lost == 0);
}

TEST_CASE("with a floor above the axis the front wall closes the trough above the tube",
          "[feeder]") {
  // the floor 20 mm above the axis, at the tube's top: the trough's straight
  // sides rise above the tube, and between the tube and the floor the front
  // wall (x = 0) is all that keeps the trough's particles out of the space
  // around the tube (a wall from the floor up left it open: particles leaked)
  const SceneSetup setup = feeder(600, 0.0, false, 0.02);
  const Scene& scene = setup.scene;
  const Body& bin = scene.bodies[setup.feeder.bin_body];
  const double rc = setup.feeder.dimensions.casing_radius, hf = 0.02;
  for (double y : {-0.75 * rc, 0.5 * rc, 0.9 * rc}) {
    // halfway between the tube's top and the floor, 1 mm behind the front wall
    const double z = 0.5 * (std::sqrt(rc * rc - y * y) + hf);
    const Vec3 p(-0.001, y, z);
    double nearest = 1;
    std::string which;
    for (std::size_t k = 0; k < bin.parts.size(); ++k) {
      WallSample w;
      if (query_wall(bin, BodyPose{}, *bin.parts[k], p, 0.01, w) && w.distance < nearest) {
        nearest = w.distance;
        which = bin.part_names[k];
      }
    }
    INFO("at y = " << y << " m, z = " << z << " m: nearest bin part " << which << " at "
                   << nearest << " m");
    CHECK(which == "front");
    CHECK(nearest == Approx(0.001).margin(1e-9));
  }
}

TEST_CASE("a feeder voxel too coarse for the blade level set names the file and line and key",
          "[feeder]") {
  std::string text = feeder_text(600, 0, false);
  text.replace(text.find("voxel_size = 0.0004"), 19, "voxel_size = 0.001");
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + text.find("voxel_size"), '\n'));
  CHECK_THROWS_WITH(read_setup_text(text, "feeder-test.toml"),
                    Catch::Contains("feeder-test.toml:" + std::to_string(line) + ": feeder.voxel_size") &&
                        Catch::Contains("0.001 m") && Catch::Contains("at most 0.0005 m works"));
}

TEST_CASE("a bin no higher than its casing or a pour reaching under its floor is refused by the key",
          "[feeder]") {
  // both once ran, and failed only when the particles left through the gap
  std::string low = feeder_text(600, 0, false);
  low.replace(low.find("bin_height = 0.060"), 18, "bin_height = 0.010");
  CHECK_THROWS_WITH(read_setup_text(low, "feeder-test.toml"),
                    Catch::Contains("feeder.bin_height: the bin's top (10.000 mm above the axis) "
                                    "must be above the casing's (20.000 mm)"));
  std::string deep = feeder_text(600, 0, false);
  deep.replace(deep.find("pour_depth = 0.025"), 18, "pour_depth = 0.080");
  CHECK_THROWS_WITH(read_setup_text(deep, "feeder-test.toml"),
                    Catch::Contains("feeder.pour_depth: the pour region (80.000 mm under the "
                                    "bin's top) must stay above the floor, 60.000 mm under it"));
}

TEST_CASE("blade tips measured past the screw and a velocity grid too fine are refused at their keys",
          "[feeder]") {
  setenv("SCREWDEM_CACHE", (std::string(SCREWDEM_BINARY_DIR) + "/test-cache").c_str(), 1);
  const std::string base = feeder_text(600, 0, false);
  const Feeder built = feeder(600, 0, false).feeder;
  const double lo = built.design.start, hi = built.design.end();
  auto line_of = [](const std::string& text, const std::string& key) {
    return "feeder-test.toml:" +
           std::to_string(1 + std::count(text.begin(), text.begin() + text.find(key), '\n')) + ":";
  };
  // past an end the nearest crossing was the end's, reported as a tip there
  const std::string inside = base + "[measure]\nblade_tips = [" + std::to_string(0.5 * (lo + hi)) + "]\n";
  CHECK_NOTHROW(read_setup_text(inside, "feeder-test.toml"));
  const std::string past = base + "[measure]\nblade_tips = [" + std::to_string(0.5 * (lo + hi)) +
                           ", " + std::to_string(hi + 0.01) + "]\n";
  CHECK_THROWS_WITH(read_setup_text(past, "feeder-test.toml"),
                    Catch::Contains(line_of(past, "blade_tips") + " measure.blade_tips: entry 2") &&
                        Catch::Contains("lies past the screw"));
  // refused when the scene is read, before a run makes its output folder
  const std::string fine = base + "[measure.velocity_field]\ncell = 1e-6\n";
  CHECK_THROWS_WITH(read_setup_text(fine, "feeder-test.toml"),
                    Catch::Contains(line_of(fine, "cell = 1e-6") + " measure.velocity_field.cell") &&
                        Catch::Contains("more than 5e+07"));
  CHECK_NOTHROW(read_setup_text(base + "[measure.velocity_field]\ncell = 0.005\n", "feeder-test.toml"));
}
