// Scene files: defaults, and errors that name the file, line and key.
#include <catch2/catch.hpp>

#include "core/error.h"
#include "io/scene_file.h"
#include "support.h"

using namespace screwdem;
using Catch::Matchers::Contains;

namespace {

const std::string kBase = test::scene_text({}, "[domain]\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n");

std::string error_of(const std::string& text) {
  try {
    read_scene_text(text, "bad.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("the built-in scene reads and records every default", "[scene_file]") {
  const Scene s = read_scene_text(builtin_scene_text(), "default.toml");
  CHECK(s.particle_types.size() == 1);
  CHECK(s.particle_types[0].radius == Approx(0.002));
  CHECK(s.dt == Approx(0.2 * s.rayleigh_time));
  // Rayleigh time pi R sqrt(rho / G) / (0.1631 nu + 0.8766) of the study's particles
  // (Li, Hou, Dong, Zou and Yu 2019: R = 2 mm, 2500 kg/m^3, E = 1e8 Pa; nu = 0.3)
  CHECK(s.rayleigh_time == Approx(5.47e-5).epsilon(0.01));
  // the resolved text holds defaults that the file did not give
  CHECK_THAT(s.resolved_text, Contains("value = 0.0"));
  CHECK_THAT(s.resolved_text, Contains("cohesion_range"));
  // and reads back to the same scene
  const Scene again = read_scene_text(s.resolved_text, "resolved.toml");
  CHECK(again.dt == s.dt);
  CHECK(again.resolved_text == s.resolved_text);
}

namespace {
// the place of the second line after kBase, "bad.toml:N:"
std::string second_line_after_base() {
  return "bad.toml:" + std::to_string(std::count(kBase.begin(), kBase.end(), '\n') + 2) + ":";
}
}  // namespace

TEST_CASE("an unknown key is refused with file, line and the keys expected", "[scene_file]") {
  const std::string e = error_of(kBase + "[contact]\nsliding_frction = 0.3\n");
  CHECK_THAT(e, Contains(second_line_after_base()));
  CHECK_THAT(e, Contains("unknown key 'contact.sliding_frction'"));
  CHECK_THAT(e, Contains("sliding_friction"));
  // a misspelt optional table: the tables the scene leaves out are expected too
  const std::string table = error_of(kBase + "[feder]\nrpm = 600\n");
  CHECK_THAT(table, Contains("unknown key 'feder'") && Contains(" feeder ") &&
                        Contains(" bulk ") && Contains(" initial_overlap "));
}

TEST_CASE("a misspelt table is named before what its absence breaks", "[scene_file]") {
  // [[xmaterials]] once failed as "no material named ...", hiding the
  // misspelling, which the unknown-key check finds only at the end
  std::string text = kBase;
  for (std::string::size_type at = 0; (at = text.find("[[materials]]", at)) != std::string::npos;
       at += 14)
    text.replace(at, 13, "[[xmaterials]]");
  const std::string e = error_of(text);
  CHECK_THAT(e, Contains("bad.toml:") && Contains("xmaterials: unknown table") &&
                    Contains(" materials ") && Contains("reading on, the scene failed with"));
  // a scene that reads is never refused by the list of tables
  CHECK(error_of(kBase) == "no error");
}

TEST_CASE("a wrong type is refused with file, line and key", "[scene_file]") {
  const std::string e = error_of(kBase + "[neighbours]\nskin = \"small\"\n");
  CHECK_THAT(e, Contains(second_line_after_base()));
  CHECK_THAT(e, Contains("neighbours.skin"));
  CHECK_THAT(e, Contains("expected a number"));
}

TEST_CASE("an out-of-range value is refused with the range", "[scene_file]") {
  const std::string e = error_of(kBase + "[contact]\nsliding_friction = -0.1\n");
  CHECK_THAT(e, Contains("contact.sliding_friction"));
  CHECK_THAT(e, Contains("[0, 10]"));
  const std::string line = error_of(kBase + "[contact]\nsliding_friction = -0.1\n");
  // the line number is that of the key: count the lines of kBase
  const auto lines = std::count(kBase.begin(), kBase.end(), '\n');
  CHECK_THAT(line, Contains("bad.toml:" + std::to_string(lines + 2) + ":"));
}

TEST_CASE("unknown names and syntax errors are refused clearly", "[scene_file]") {
  CHECK_THAT(error_of(kBase + "[[walls]]\nname = \"w\"\nmaterial = \"steel\"\nshape = \"plane\"\npoint = [0,0,0]\nnormal = [0,0,1]\n"),
             Contains("no material named \"steel\""));
  CHECK_THAT(error_of(kBase + "[[walls]]\nname = \"w\"\nmaterial = \"glass\"\nshape = \"cone\"\n"),
             Contains("walls[0].shape") && Contains("expected one of") && Contains("plane"));
  CHECK_THAT(error_of(kBase + "[contact\n"),
             Contains("bad.toml:") && Contains("TOML syntax error"));
  CHECK_THAT(error_of(kBase + "[gravity]\nvector = [0, 0]\n"), Contains("expected 3 numbers"));
  CHECK_THAT(error_of(kBase + "[gravity]\nvector = [0, 0, nan]\n"), Contains("finite"));
}

TEST_CASE("a scene name that would put its outputs outside the output folder is refused",
          "[scene_file]") {
  // [scene] name is the stem of NAME.h5 and NAME.xmf in the output folder
  auto named = [](const std::string& name) {
    std::string text = kBase;
    text.replace(text.find("name = \"test\""), 13, "name = \"" + name + "\"");
    return error_of(text);
  };
  CHECK(named("feeder A, 600 rpm") == "no error");
  for (const char* bad : {"../escaped", "a/b", "", ".hidden", "back\\\\slash"}) {
    CAPTURE(bad);
    CHECK_THAT(named(bad), Contains("bad.toml:") && Contains("scene.name") &&
                               Contains("expected a file stem"));
  }
}

TEST_CASE("a time beyond the steps a run can take is refused by its key", "[scene_file]") {
  // each once overflowed a step count or never ended: an interval of 1e300
  // s (written every -2^63 steps), a step of 1e-300 s, a pour of 1e-300
  // particles/s whose default max_time is infinite, a fill starting at 1e300 s
  CHECK_THAT(error_of(kBase + "[output]\nseries_interval = 1e300\n"),
             Contains("output.series_interval = 1e+300 s is") && Contains("time steps of dt"));
  CHECK_THAT(error_of(kBase + "[time_step]\nvalue = 1e-300\n"),
             Contains("settle.min_time = 0.05 s is 5e+298 time steps of dt = 1e-300 s"));
  CHECK_THAT(error_of(kBase + "[[materials]]\nname = \"stiff\"\nyoungs_modulus = 1e300\n"
                              "[[particle_types]]\nname = \"q\"\nmaterial = \"stiff\"\n"
                              "diameter = 0.004\n"),
             Contains("of the Rayleigh time") && Contains("check youngs_modulus and density"));
  const std::string fill =
      "[[fill]]\nname = \"slow\"\ntype = \"p\"\nmethod = \"pour\"\ncount = 10\n"
      "region = { min = [0.01, 0.01, 0.01], max = [0.09, 0.09, 0.09] }\n";
  CHECK_THAT(error_of(kBase + fill + "rate = 1e-300\n"), Contains("fill 'slow': max_time = "));
  CHECK_THAT(error_of(kBase + fill + "rate = 100\nstart_time = 1e300\n"),
             Contains("fill 'slow': start_time = 1e+300 s"));
  CHECK(error_of(kBase + fill + "rate = 100\n") == "no error");
}

TEST_CASE("initial motions beyond any granular flow's are refused by the key", "[scene_file]") {
  // a spin of 1e300 rad/s once ran to the end with an infinite rotational energy
  const std::string fill =
      "[[fill]]\nname = \"spun\"\ntype = \"p\"\ncount = 10\n"
      "region = { min = [0.01, 0.01, 0.01], max = [0.09, 0.09, 0.09] }\n";
  CHECK_THAT(error_of(kBase + fill + "angular_velocity = [1e300, 0, 0]\n"),
             Contains("fill 'spun': |angular_velocity| 1e+300 rad/s is above the 1e+08 rad/s"));
  CHECK_THAT(error_of(kBase + fill + "velocity_spread = 2e4\n"),
             Contains("fill 'spun': velocity_spread 20000 m/s is above the 10000 m/s"));
  CHECK_THAT(error_of(kBase + "[[particles]]\ntype = \"p\"\nposition = [0.05, 0.05, 0.05]\n"
                              "velocity = [0, 0, -3e4]\n"),
             Contains("particle bad.toml:") && Contains("|velocity| 30000 m/s"));
  CHECK(error_of(kBase + fill + "velocity = [0, 0, -100]\nangular_velocity = [0, 1e4, 0]\n") ==
        "no error");
}

TEST_CASE("contradictions in a scene are refused by the key", "[scene_file]") {
  // each was once taken without a word
  const std::string trough = "[[walls]]\nname = \"t\"\nmaterial = \"glass\"\nshape = \"trough\"\n"
                             "start = [0.01, 0.05, 0.05]\nend = [0.09, 0.05, 0.05]\nradius = 0.02\n";
  CHECK_THAT(error_of(kBase + trough + "opening = [0, 0, 0]\n"),
             Contains("walls[0].opening: expected a direction across the trough's axis"));
  CHECK_THAT(error_of(kBase + trough + "opening = [2, 0, 0]\n"),
             Contains("walls[0].opening") && Contains("got [2, 0, 0]"));
  CHECK(error_of(kBase + trough + "opening = [0, 1, 1]\n") == "no error");
  CHECK_THAT(error_of(kBase + trough + trough), Contains("walls[1].name: two walls named \"t\""));
  CHECK_THAT(error_of(std::string(kBase).replace(kBase.find("[settle]\n"), 9,
                                                 "[settle]\nmin_time = 0.5\nmax_time = 0.05\n")),
             Contains("settle.max_time: expected at least min_time"));
  CHECK_THAT(error_of(kBase + "[[particle_types]]\nname = \"p\"\nmaterial = \"glass\"\n"
                              "diameter = 0.003\n"),
             Contains("particle_types[1].name: two particle types named \"p\""));
  const std::string box = "[[measure.box]]\nname = \"b\"\nmin = [0, 0, 0]\nmax = [0.1, 0.1, 0.1]\n";
  CHECK_THAT(error_of(kBase + "[measure]\n" + box + box),
             Contains("measure.box[1].name: a second box named \"b\""));
}

TEST_CASE("the thread balance is named in the scene, lists by default", "[scene_file]") {
  auto with = [](const std::string& line) {
    std::string t = kBase;
    const std::string key = "threads = 1\n";
    return t.replace(t.find(key), key.size(), key + line);
  };
  CHECK(read_scene_text(kBase, "s.toml").thread_balance == Scene::ThreadBalance::lists);
  CHECK_THAT(read_scene_text(kBase, "s.toml").resolved_text, Contains("thread_balance = 'lists'"));
  CHECK(read_scene_text(with("thread_balance = \"measured\"\n"), "s.toml").thread_balance ==
        Scene::ThreadBalance::measured);
  const std::string e = error_of(with("thread_balance = \"fastest\"\n"));
  CHECK_THAT(e, Contains("scene.thread_balance"));
  CHECK_THAT(e, Contains("expected one of"));
}

TEST_CASE("a time step just below the stable limit runs, just above it is refused",
          "[scene_file][hard]") {
  const Scene ok = read_scene_text(kBase + "[time_step]\nrayleigh_fraction = 0.499\n", "ok.toml");
  CHECK(ok.dt < 0.5 * ok.rayleigh_time);
  const std::string e = error_of(kBase + "[time_step]\nrayleigh_fraction = 0.501\n");
  CHECK_THAT(e, Contains("above the stable limit"));
  CHECK_THAT(e, Contains("time_step.force"));
  const Scene forced = read_scene_text(kBase + "[time_step]\nrayleigh_fraction = 0.6\nforce = true\n", "f.toml");
  CHECK(forced.dt > 0.5 * forced.rayleigh_time);
}

TEST_CASE("a fill count no packing can hold is refused with the figures before allocation",
          "[scene_file]") {
  // 4 mm particles: a 0.1 m box holds at most 0.74 x 1e-3 / 3.35e-8 = 22 100
  const std::string random_fill =
      "[[fill]]\ntype = \"p\"\nregion = { min = [0.01, 0.01, 0.01], max = [0.09, 0.09, 0.09] }\n"
      "count = 1000000000\n";
  const std::string e = error_of(kBase + random_fill);
  CHECK_THAT(e, Contains("bad.toml"));
  CHECK_THAT(e, Contains("fill 'fill': count = 1000000000"));
  CHECK_THAT(e, Contains("cannot fit"));
  CHECK_THAT(e, Contains("at the densest packing"));
  // a pour's particles leave its region: the bound is the domain's
  const std::string pour =
      "[[fill]]\ntype = \"p\"\nmethod = \"pour\"\nrate = 1e5\n"
      "region = { min = [0.01, 0.01, 0.08], max = [0.09, 0.09, 0.09] }\ncount = 30000\n";
  const std::string p = error_of(kBase + pour);
  CHECK_THAT(p, Contains("the domain of"));
  CHECK_THAT(p, Contains("holds at most 22"));
  // a count that fits passes
  CHECK(error_of(kBase + "[[fill]]\ntype = \"p\"\nregion = { min = [0.01, 0.01, 0.01], max = "
                         "[0.09, 0.09, 0.09] }\ncount = 1000\n") == "no error");
}

TEST_CASE("a fill whose particles cannot fit the machine's memory is refused before allocation",
          "[scene_file]") {
  // 1e9 particles fit a 10 m box, but need about 1 TB
  const std::string big =
      test::scene_text({}, "[domain]\nmin = [0, 0, 0]\nmax = [10, 10, 10]\n") +
      "[[fill]]\ntype = \"p\"\nregion = { min = [0, 0, 0], max = [10, 10, 10] }\n"
      "count = 1000000000\n";
  const std::string e = error_of(big);
  CHECK_THAT(e, Contains("bad.toml"));
  CHECK_THAT(e, Contains("particles need about 1024 GB"));
  CHECK_THAT(e, Contains("of memory"));
}

TEST_CASE("a scene path that is a folder is refused as a folder", "[scene_file]") {
  const std::string dir = std::string(SCREWDEM_SOURCE_DIR) + "/data/scenes";
  CHECK_THROWS_WITH(read_setup_file(dir), Contains(dir + ": is a folder, expected a scene file"));
  CHECK_THROWS_WITH(read_setup_file(dir + "/none.toml"),
                    Contains("none.toml: cannot open a scene file: No such file or directory"));
  // a device that never ends is refused at the size limit, not read until the memory is gone
  CHECK_THROWS_WITH(read_setup_file("/dev/zero"),
                    Contains("/dev/zero: more than 512 MiB, expected a scene file"));
}
