// The bulk tests end to end: a small heap poured on a disc and a small bed
// poured into a cup, run through the run driver; each writes its figure to
// summary.json and its picture.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/run_job.h"
#include "io/scene_file.h"
#include "bulk_support.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// soft particles (E = 1e7 Pa: a step three times the study's) keep it short
const std::string kPowder =
    "[scene]\nname = \"NAME\"\nthreads = 1\n"
    "[[materials]]\nname = \"powder\"\nyoungs_modulus = 1e7\ndensity = 2500\n"
    "[contact]\nsliding_friction = 0.5\nrolling_friction = 0.1\n"
    "[[particle_types]]\nname = \"p\"\nmaterial = \"powder\"\ndiameter = 0.004\n"
    "[settle]\nmin_time = 0.05\nmax_time = 0.6\nkinetic_energy_per_particle = 1e-8\n"
    "[output]\nsnapshot_interval = 0\n";

// the heaps' base: a 20 mm disc, and an outlet under it for what runs off
const std::string kDisc =
    "[[walls]]\nname = \"disc\"\nmaterial = \"powder\"\nshape = \"solid_cylinder\"\n"
    "start = [0, 0, -0.005]\nend = [0, 0, 0]\nradius = 0.02\n";
const std::string kCatch =
    "[[outlets]]\nregion = { min = [-0.1, -0.1, -0.05], max = [0.1, 0.1, -0.02] }\n"
    "[domain]\nmin = [-0.1, -0.1, -0.05]\nmax = [0.1, 0.1, 0.1]\n";

std::string named(const std::string& name) {
  std::string t = kPowder;
  return t.replace(t.find("NAME"), 4, name);
}

// a heap's scene: 2 mm particles, the disc, `middle` (walls, fill), the
// outlet under the disc, then `tail` ([run]), and the repose measurement
// over the disc
std::string heap_scene(const std::string& name, const std::string& middle,
                       const std::string& tail = "") {
  std::string text = named(name);
  text.replace(text.find("diameter = 0.004"), 16, "diameter = 0.002");
  return text + kDisc + middle + kCatch + tail +
         "[bulk]\ntest = \"repose\"\ncentre = [0, 0, 0]\nradius = 0.02\nsectors = 4\n";
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("a heap poured on a disc gives an angle of repose in summary.json and heap.png",
          "[bulk_test]") {
  // 2 mm particles poured onto a 20 mm disc: a heap ten diameters in radius
  // (about 700 particles), what does not fit runs off into the outlet
  const RunSummary r = run_bulk_scene(
      heap_scene("heap",
                 "[[fill]]\ntype = \"p\"\nmethod = \"pour\"\nregion = { min = [-0.003, -0.003, 0.02], max = [0.003, 0.003, 0.03] }\n"
                 "count = 900\nrate = 3000\nvelocity = [0, 0, -0.3]\n"),
      "heap");
  REQUIRE(r.status == RunStatus::completed);
  REQUIRE(r.bulk_test == "angle_of_repose");
  // a heap, neither a flat spread nor a column, measured on every sector
  CHECK(bulk_figure(r, "angle_deg") > 5);
  CHECK(bulk_figure(r, "angle_deg") < 45);
  CHECK(bulk_figure(r, "uncertainty_deg") >= 0);
  CHECK(bulk_figure(r, "uncertainty_deg") < bulk_figure(r, "angle_deg") / 2);
  CHECK(bulk_figure(r, "sectors") == 4);
  // what ran off the disc was discharged, none lost
  CHECK(r.lost == 0);
  CHECK(r.discharged > 0);
  const std::string summary = slurp(r.summary_path);
  CHECK_THAT(summary, Contains("\"bulk\": {"));
  CHECK_THAT(summary, Contains("\"test\": \"angle_of_repose\""));
  CHECK_THAT(summary, Contains("\"angle_deg\":"));
  CHECK(std::find(r.plots.begin(), r.plots.end(), (fs::path(r.summary_path).parent_path() / "heap.png").string()) != r.plots.end());
}

TEST_CASE("a bed poured into a cup gives a bulk density between loose and close random packing",
          "[bulk_test]") {
  const RunSummary r = run_bulk_scene(
      named("bed") +
          "[[walls]]\nname = \"cup\"\nmaterial = \"powder\"\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.04, 0.04, 0.08]\n"
          "[[fill]]\ntype = \"p\"\nmethod = \"pour\"\nregion = { min = [0.003, 0.003, 0.04], max = [0.037, 0.037, 0.075] }\n"
          "count = 500\nrate = 20000\n"
          "[bulk]\ntest = \"density\"\ncontainer = { min = [0, 0, 0], max = [0.04, 0.04, 0.08] }\n",
      "bed");
  REQUIRE(r.status == RunStatus::completed);
  REQUIRE(r.bulk_test == "bulk_density");
  // monosized spheres pack between random loose (about 0.55) and random close
  // (0.64) packing; a small cup's walls loosen it, so 0.45 .. 0.66
  CHECK(bulk_figure(r, "solid_fraction") > 0.45);
  CHECK(bulk_figure(r, "solid_fraction") < 0.66);
  CHECK(bulk_figure(r, "density_kg_per_m3") == Approx(2500 * bulk_figure(r, "solid_fraction")).epsilon(1e-9));
  CHECK_THAT(slurp(r.summary_path), Contains("\"density_kg_per_m3\":"));
}

TEST_CASE("taps compact a poured bed: the tapped density and the Hausner ratio are written",
          "[bulk_test]") {
  const RunSummary r = run_bulk_scene(
      named("tapped") +
          "[[walls]]\nname = \"cup\"\nmaterial = \"powder\"\nshape = \"box\"\nmin = [0, 0, 0]\nmax = [0.04, 0.04, 0.08]\n"
          "[[fill]]\ntype = \"p\"\nmethod = \"pour\"\nregion = { min = [0.003, 0.003, 0.04], max = [0.037, 0.037, 0.075] }\n"
          "count = 500\nrate = 20000\n"
          "[run]\nduration = 0.4\n"
          "[bulk]\ntest = \"density\"\ncontainer = { min = [0, 0, 0], max = [0.04, 0.04, 0.08] }\n"
          "taps = 6\ntap_height = 0.005\ntap_interval = 0.06\n",
      "tapped");
  REQUIRE(r.status == RunStatus::completed);
  const double poured = bulk_figure(r, "poured_density_kg_per_m3");
  const double tapped = bulk_figure(r, "tapped_density_kg_per_m3");
  // six drops of 5 mm bring the bed closer: denser, not looser
  CHECK(tapped > poured);
  CHECK(bulk_figure(r, "hausner_ratio") == Approx(tapped / poured));
  CHECK(bulk_figure(r, "hausner_ratio") < 1.25);
  CHECK(bulk_figure(r, "taps") == 6);
  CHECK_THAT(r.bulk_line, Contains("Hausner ratio"));
}

TEST_CASE("a cylinder lifted off a column leaves a heap wider and lower than the column",
          "[bulk_test]") {
  // data/scenes/repose-cylinder.toml in small: 300 particles of 2 mm poured
  // into an open tube of 6 mm radius on a 20 mm disc (a column about 18 mm
  // high), the tube lifted 30 mm in the run phase
  const RunSummary r = run_bulk_scene(
      heap_scene("lifted",
                 "[[walls]]\nname = \"tube\"\nmaterial = \"powder\"\nshape = \"cylinder\"\n"
                 "start = [0, 0, 0.0005]\nend = [0, 0, 0.04]\nradius = 0.006\n"
                 "motion = { type = \"translation\", segments = [{ until = 0.3, velocity = [0, 0, 0.1] }, "
                 "{ until = 0.6, velocity = [0, 0, 0] }] }\n"
                 "[[fill]]\ntype = \"p\"\nmethod = \"pour\"\nregion = { min = [-0.003, -0.003, 0.002], max = [0.003, 0.003, 0.035] }\n"
                 "count = 300\nrate = 20000\nvelocity = [0, 0, -0.2]\n",
                 "[run]\nduration = 0.6\n"),
      "lifted");
  REQUIRE(r.status == RunStatus::completed);
  REQUIRE(r.bulk_test == "angle_of_repose");
  INFO("angle " << bulk_figure(r, "angle_deg") << " deg, heap " << bulk_figure(r, "heap_height_m")
                << " m high, " << bulk_figure(r, "heap_radius_m") << " m in radius");
  // the tube went: the powder spread past its wall and slumped below the
  // column's height (300 particles of 2 mm at a solid fraction of about 0.6
  // fill 6 mm of radius to about 18 mm)
  CHECK(bulk_figure(r, "heap_radius_m") > 0.008);
  CHECK(bulk_figure(r, "heap_height_m") < 0.015);
  CHECK(bulk_figure(r, "angle_deg") > 5);
  CHECK(bulk_figure(r, "angle_deg") < 45);
  CHECK(r.lost == 0);
}
