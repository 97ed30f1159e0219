// Design files: the shipped screws A, B, C, D, defaults, and errors that name
// file, line and key.
#include <catch2/catch.hpp>
#include <string>

#include "io/design_file.h"
#include "core/error.h"
#include "screws/design.h"

using namespace screwdem;

namespace {

std::string design_path(const std::string& name) {
  return std::string(SCREWDEM_SOURCE_DIR) + "/screws/designs/" + name + ".toml";
}

// the message of the Error that reading `text` throws ("" if none)
std::string error_of(const std::string& text) {
  try {
    read_design_text(text, "bad.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kMinimal = R"(name = "m"
[blade]
[[blade.pitches]]
radius = 0.019
)";

}  // namespace

TEST_CASE("the study's screws A, B and C read as the study describes them", "[screws]") {
  for (const char* name : {"A", "B", "C"}) {
    const ScrewDesign d = read_design_file(design_path(name));
    CHECK(d.name == name);
    CHECK(d.shaft_diameter == Approx(0.012));
    REQUIRE(d.pitch.size() == 1);
    CHECK(d.pitch[0].pitch == Approx(0.036));
    CHECK(d.start == Approx(-0.150));
    CHECK(d.end() == Approx(0.150));
    CHECK(d.blade_turns == Approx(8));
    CHECK(d.flights == 1);
    CHECK(d.handedness == Handedness::right);
    CHECK(d.axis.isApprox(Vec3(1, 0, 0)));
    CHECK(d.zero_direction.isApprox(Vec3(0, 1, 0)));
    CHECK(d.quarter_direction().isApprox(Vec3(0, 0, 1)));
  }
  const ScrewDesign a = read_design_file(design_path("A"));
  REQUIRE(a.patterns.size() == 1);
  CHECK(a.patterns[0].segments.size() == 1);
  CHECK(a.patterns[0].segments[0].radius == Approx(0.019));

  const ScrewDesign b = read_design_file(design_path("B"));
  REQUIRE(b.patterns.size() == 1);
  REQUIRE(b.patterns[0].segments.size() == 2);
  CHECK(b.patterns[0].segments[0].radius == Approx(0.019));
  CHECK(b.patterns[0].segments[1].radius == Approx(0.009));
  CHECK(b.patterns[0].segments[1].from == Approx(0.5));

  const ScrewDesign c = read_design_file(design_path("C"));
  REQUIRE(c.patterns.size() == 2);
  CHECK(c.patterns[0].segments.size() == 2);
  CHECK(c.patterns[1].segments.size() == 1);
  CHECK(c.patterns[1].segments[0].radius == Approx(0.019));
}

TEST_CASE("the extra design D has a pitch profile, an end and blended transitions", "[screws]") {
  const ScrewDesign d = read_design_file(design_path("D"));
  REQUIRE(d.pitch.size() == 2);
  CHECK(d.pitch[0].pitch == Approx(0.024));
  CHECK(d.pitch[1].pitch == Approx(0.036));
  CHECK(d.transition == Approx(0.05));
  CHECK(d.patterns.size() == 3);
  CHECK(d.blade_turns > 8);  // the short pitches in the bin give more turns than 288 mm / 36 mm
}

TEST_CASE("design defaults are the study's values and the documented choices", "[screws]") {
  const ScrewDesign d = read_design_text(kMinimal, "m.toml");
  CHECK(d.start == Approx(-0.150));
  CHECK(d.length == Approx(0.300));
  CHECK(d.shaft_diameter == Approx(0.012));
  CHECK(d.pitch[0].pitch == Approx(0.036));
  CHECK(d.blade_thickness == Approx(0.002));
  CHECK(d.blade_start == Approx(-0.149));
  // the default end is 1 mm inside the shaft end: (298 mm - 2 mm thickness) / 36 mm turns
  CHECK(d.blade_turns == Approx((0.298 - 0.002) / 0.036));
  CHECK(d.flights == 1);
  CHECK(d.handedness == Handedness::right);
  CHECK(d.transition == 0);
}

TEST_CASE("a tilted axis gets a zero direction normal to it", "[screws]") {
  const ScrewDesign d =
      read_design_text(std::string(kMinimal) + "[axis]\ndirection = [0, 2, 0]\n", "m.toml");
  CHECK(d.axis.isApprox(Vec3(0, 1, 0)));
  CHECK(std::abs(d.zero_direction.dot(d.axis)) < 1e-12);
  CHECK(d.zero_direction.isApprox(Vec3(0, 0, 1)));
  const std::string e = error_of(std::string(kMinimal) +
                                 "[axis]\ndirection = [0, 0, 1]\nzero_direction = [0, 0, 3]\n");
  CHECK_THAT(e, Catch::Contains("bad.toml:7") && Catch::Contains("axis.zero_direction") &&
                    Catch::Contains("parallel"));
}

TEST_CASE("bad design files give errors naming file, line and key", "[screws]") {
  SECTION("unknown key") {
    const std::string e =
        error_of("name = \"x\"\ncolour = \"red\"\n[blade]\n[[blade.pitches]]\nradius = 0.019\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:2") && Catch::Contains("unknown key 'colour'"));
  }
  SECTION("unknown key inside a segment") {
    const std::string e = error_of(R"(name = "x"
[blade]
[[blade.pitches]]
segments = [{ from = 0.0, to = 0.5, radius = 0.019 },
            { from = 0.5, to = 1.0, radius = 0.009, colour = 1 }]
)");
    CHECK_THAT(
        e, Catch::Contains("bad.toml:5") && Catch::Contains("blade.pitches[0].segments[1].colour"));
  }
  SECTION("radius below the shaft") {
    const std::string e = error_of(R"(name = "x"
shaft_diameter = 0.012
[blade]
[[blade.pitches]]
radius = 0.019
[[blade.pitches]]
segments = [{ from = 0.0, to = 0.5, radius = 0.019 },
            { from = 0.5, to = 1.0, radius = 0.005 }]
)");
    CHECK_THAT(e, Catch::Contains("bad.toml:8") &&
                      Catch::Contains("blade.pitches[1].segments[1].radius") &&
                      Catch::Contains("shaft radius"));
  }
  SECTION("radius below the shaft, all-round form") {
    const std::string e = error_of("name = \"x\"\n[blade]\n[[blade.pitches]]\nradius = 0.004\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:4") && Catch::Contains("blade.pitches[0].radius"));
  }
  SECTION("negative pitch") {
    const std::string e = error_of(std::string(kMinimal) + "[pitch]\nvalue = -0.036\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:6") && Catch::Contains("pitch.value") &&
                      Catch::Contains("(0, inf)"));
  }
  SECTION("negative pitch in a profile") {
    const std::string e = error_of(
        std::string(kMinimal) +
        "[pitch]\nprofile = [{ at = 0.0, pitch = 0.03 },\n { at = 0.1, pitch = -0.03 }]\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:7") && Catch::Contains("pitch.profile[1].pitch"));
  }
  SECTION("flights = 3") {
    const std::string e =
        error_of("name = \"x\"\nflights = 3\n[blade]\n[[blade.pitches]]\nradius = 0.019\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:2") && Catch::Contains("flights") &&
                      Catch::Contains("[1, 2]"));
  }
  SECTION("handedness") {
    const std::string e =
        error_of("name = \"x\"\nhandedness = \"up\"\n[blade]\n[[blade.pitches]]\nradius = 0.019\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:2") && Catch::Contains("handedness") &&
                      Catch::Contains("\"left\""));
  }
  SECTION("a blade too thick for its pitch") {
    const std::string e = error_of(
        "name = \"x\"\nflights = 2\n[blade]\nthickness = 0.02\n[[blade.pitches]]\nradius = "
        "0.019\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:4") && Catch::Contains("blade.thickness") &&
                      Catch::Contains("overlap"));
  }
  SECTION("a blade longer than the shaft") {
    const std::string e =
        error_of("name = \"x\"\n[blade]\nturns = 9\n[[blade.pitches]]\nradius = 0.019\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:3") && Catch::Contains("blade.turns") &&
                      Catch::Contains("shaft end"));
  }
  SECTION("a blade starting on the shaft end") {
    const std::string e =
        error_of("name = \"x\"\n[blade]\nstart = -0.150\n[[blade.pitches]]\nradius = 0.019\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:3") && Catch::Contains("blade.start"));
  }
  SECTION("segments with a gap") {
    const std::string e = error_of(R"(name = "x"
[blade]
[[blade.pitches]]
segments = [{ from = 0.0, to = 0.4, radius = 0.019 }, { from = 0.5, to = 1.0, radius = 0.009 }]
)");
    CHECK_THAT(
        e, Catch::Contains("bad.toml:4") && Catch::Contains("blade.pitches[0].segments[1].from"));
  }
  SECTION("segments short of a whole turn") {
    const std::string e = error_of(R"(name = "x"
[blade]
[[blade.pitches]]
segments = [{ from = 0.0, to = 0.5, radius = 0.019 }, { from = 0.5, to = 0.9, radius = 0.009 }]
)");
    CHECK_THAT(e, Catch::Contains("bad.toml:4") && Catch::Contains("blade.pitches[0].segments[1].to") &&
                      Catch::Contains("end at 1"));
  }
  SECTION("a transition wider than a segment") {
    const std::string e = error_of(R"(name = "x"
[blade]
transition = 0.3
[[blade.pitches]]
segments = [{ from = 0.0, to = 0.2, radius = 0.019 }, { from = 0.2, to = 1.0, radius = 0.009 }]
)");
    CHECK_THAT(e, Catch::Contains("bad.toml:3") && Catch::Contains("blade.transition"));
  }
  SECTION("both turns and end") {
    const std::string e = error_of(
        "name = \"x\"\n[blade]\nturns = 2\nend = 0.1\n[[blade.pitches]]\nradius = 0.019\n");
    CHECK_THAT(e, Catch::Contains("bad.toml:4") && Catch::Contains("blade.end"));
  }
  SECTION("no pitches") {
    const std::string e = error_of("name = \"x\"\n[blade]\nthickness = 0.002\n");
    CHECK_THAT(e, Catch::Contains("bad.toml") && Catch::Contains("blade.pitches"));
  }
  SECTION("missing name") {
    CHECK_THAT(error_of("[blade]\n[[blade.pitches]]\nradius = 0.019\n"),
               Catch::Contains("bad.toml:1: name: missing; expected a string"));
  }
  SECTION("syntax error") {
    CHECK_THAT(error_of("name = \"x\"\nlength = = 3\n"), Catch::Contains("bad.toml:2"));
  }
}

TEST_CASE("a missing design file is an error naming it", "[screws]") {
  CHECK_THROWS_WITH(read_design_file("/nonexistent/screw.toml"),
                    Catch::Contains("/nonexistent/screw.toml") &&
                        (Catch::Contains("No such file") || Catch::Contains("not found") ||
                         Catch::Contains("cannot open")));
}

TEST_CASE("designs built in code are validated too", "[screws]") {
  ScrewDesign d;
  d.name = "code";
  CHECK_NOTHROW(validate_design(d));
  d.patterns[0].segments[0].radius = 0.003;
  CHECK_THROWS_WITH(validate_design(d), Catch::Contains("blade.pitches[0].segments[0].radius"));
  d = ScrewDesign{};
  d.flights = 3;
  CHECK_THROWS_WITH(validate_design(d), Catch::Contains("flights"));
}

TEST_CASE("a design of more turns than a blade may have is refused at its key", "[screws]") {
  // a pitch of 1 um: 140 000 turns, which would mesh to gigabytes
  const std::string head = "name = \"fine\"\n[pitch]\nvalue = 1e-6\n[blade]\nthickness = 5e-7\n";
  const std::string tail = "[[blade.pitches]]\nradius = 0.019\n";
  const std::string by_turns = error_of(head + "turns = 140000\n" + tail);
  CHECK_THAT(by_turns, Catch::Contains("bad.toml:6: blade.turns: 140000 turns") &&
                           Catch::Contains("smallest pitch is 1e-06 m") &&
                           Catch::Contains("more than the 1000"));
  const std::string by_end = error_of(head + "end = -0.009\n" + tail);
  CHECK_THAT(by_end, Catch::Contains("bad.toml:6: blade.end") && Catch::Contains("more than the 1000"));
  CHECK(error_of(head + "turns = 1000\nstart = -0.149\n" + tail).empty());
}

TEST_CASE("a design path that is a folder is refused as a folder", "[screws]") {
  const std::string dir = std::string(SCREWDEM_SOURCE_DIR) + "/screws/designs";
  CHECK_THROWS_WITH(read_design_file(dir), Catch::Contains(dir + ": is a folder, expected a design file"));
}
