// Sweep files and plans: key paths into a scene, the cartesian product with
// stable case names, shared beds per (design, cohesion), and errors that
// name the sweep file's line.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "io/toml_reader.h"
#include "app/key_path.h"
#include "app/run_summary_file.h"
#include "app/sweep_file.h"
#include "app/sweep_plan.h"
#include "sweep_support.h"

using namespace screwdem;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("key paths reach nested keys and array elements by index or name", "[sweep]") {
  toml::table t = parse_toml(
      "[contact]\ncohesion = 1.0\n[[walls]]\nname = \"bin\"\n[[walls]]\nname = \"screw\"\n"
      "motion = { rpm = 10 }\n",
      "t.toml");
  set_at(t, parse_key_path("contact.cohesion"), toml::value<double>(17.0));
  set_at(t, parse_key_path("walls[screw].motion.rpm"), toml::value<int64_t>(600));
  set_at(t, parse_key_path("walls[0].open_top"), toml::value<bool>(false));
  set_at(t, parse_key_path("run.duration"), toml::value<double>(2.0));  // a new table
  CHECK(find_at(t, parse_key_path("contact.cohesion"))->value<double>() == 17.0);
  CHECK(find_at(t, parse_key_path("walls[1].motion.rpm"))->value<int64_t>() == 600);
  CHECK(find_at(t, parse_key_path("walls[bin].open_top"))->value<bool>() == false);
  CHECK(find_at(t, parse_key_path("run.duration"))->value<double>() == 2.0);
  CHECK(find_at(t, parse_key_path("walls[lid].name")) == nullptr);
  CHECK_THROWS_WITH(set_at(t, parse_key_path("walls[lid].file"), toml::value<std::string>("x")),
                    Contains("no element of 'walls' is named \"lid\"") && Contains("bin, screw"));
  CHECK_THROWS_WITH(parse_key_path("contact..cohesion"), Contains("an empty key"));
  CHECK_THROWS_WITH(parse_key_path("walls[2.rpm"), Contains("an unclosed ["));
}

TEST_CASE("a sweep file reads its parameters in order, with labels and report roles", "[sweep]") {
  const fs::path dir = test::tiny_sweep_dir("read");
  const SweepSpec s = read_sweep_text(
      "[sweep]\nbase = \"tiny-feeder.toml\"\n"
      "[parameters]\n\"feeder.screw\" = [\"A\", \"C\"]\ncontact.cohesion = [0, 17.5]\n"
      "\"feeder.rpm\" = [300, 600, 900]\n[labels]\n\"feeder.screw\" = \"screw\"\n",
      (dir / "study.toml").string());
  CHECK(s.name == "study");
  CHECK(s.case_count() == 12);
  REQUIRE(s.parameters.size() == 3);
  CHECK(s.parameters[0].label == "screw");
  CHECK(s.parameters[1].path.text == "contact.cohesion");  // a dotted key, unquoted
  CHECK(s.parameters[1].label == "cohesion");
  CHECK(s.report.design == "feeder.screw");
  CHECK(s.report.speed == "feeder.rpm");
  CHECK(s.report.compare_speed == 600);  // the study's speed
  CHECK(s.parameters[2].value_lines[1] == 6);
}

TEST_CASE("a sweep file's mistakes are refused with its line", "[sweep]") {
  const fs::path dir = test::tiny_sweep_dir("mistakes");
  const std::string f = (dir / "bad.toml").string();
  const std::string head = "[sweep]\nbase = \"tiny-feeder.toml\"\n";
  CHECK_THROWS_WITH(read_sweep_text(head + "[parameters]\n\"feeder.rpm\" = 300\n", f),
                    Contains("bad.toml:4") && Contains("expected a non-empty array"));
  CHECK_THROWS_WITH(read_sweep_text(head + "[parameters]\n\"feeder.rpm\" = [300, 300.0]\n", f),
                    Contains("bad.toml:4") && Contains("the same in a case name"));
  CHECK_THROWS_WITH(read_sweep_text(head + "[parameters]\n\"feeder.rpm\" = [300]\n[sweep2]\n", f),
                    Contains("bad.toml:5") && Contains("unknown key 'sweep2'"));
  CHECK_THROWS_WITH(
      read_sweep_text("[sweep]\nbase = \"missing.toml\"\n[parameters]\n\"a\" = [1]\n", f),
      Contains("cannot open the base scene") && Contains("missing.toml"));
  CHECK_THROWS_WITH(read_sweep_text(head + "[parameters]\n\"feeder.rpm\" = [300]\n[report]\n"
                                           "compare_speed = 450\n",
                                    f),
                    Contains("bad.toml:6") && Contains("expected one of the values of feeder.rpm"));
  CHECK_THROWS_WITH(read_sweep_text(head + "[set]\n\"feeder.rpm\" = 600\n[parameters]\n"
                                           "\"feeder.rpm\" = [300]\n",
                                    f),
                    Contains("bad.toml:4: set.\"feeder.rpm\": also a parameter (line 6)"));
  CHECK_THROWS_WITH(read_sweep_text(head + "[parameters]\n\"scene.name\" = [\"a\", \"b\"]\n", f),
                    Contains("bad.toml:4") && Contains("scene.name cannot be set or varied"));
  {
    std::string many = head + "[parameters]\n";
    for (const char* key : {"a", "b", "c", "d", "e", "f"})
      many += std::string("\"contact.") + key + "\" = [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n";
    CHECK_THROWS_WITH(read_sweep_text(many, f),
                      Contains("10 x 10 x 10 x 10 x 10 x 10 = 1000000 cases, more than the 100000"));
  }
  CHECK_THROWS_WITH(read_sweep_text("[sweep]\nbase = \"tiny-feeder.toml\"\ncheckpoint_interval = -1\n"
                                    "[parameters]\n\"feeder.rpm\" = [300]\n",
                                    f),
                    Contains("bad.toml:3") && Contains("checkpoint_interval: expected a number"));
  {
    // a [feeder] key on a base without the table once built the full-size feeder
    std::ofstream(dir / "pour.toml") << "[scene]\nname = \"pour\"\n";
    CHECK_THROWS_WITH(read_sweep_text("[sweep]\nbase = \"pour.toml\"\n[parameters]\n"
                                      "\"feeder.rpm\" = [300]\n",
                                      f),
                      Contains("bad.toml:4") && Contains("has no [feeder] table"));
  }
  // checked against the scene when planned: the value's own line
  const SweepSpec bad_value = read_sweep_text(
      head + "[parameters]\n\"feeder.rpm\" = [300,\n  -5e9]\n\"contact.cohesion\" = [0]\n", f);
  CHECK_THROWS_WITH(make_plan(bad_value, 2), Contains("bad.toml:5") &&
                                                 Contains("feeder.rpm\" = -5e+09") &&
                                                 Contains("the scene refuses it"));
  const SweepSpec bad_key =
      read_sweep_text(head + "[parameters]\n\"feeder.rmp\" = [300, 600]\n", f);
  CHECK_THROWS_WITH(make_plan(bad_key, 2), Contains("bad.toml:4") && Contains("rmp"));
}

TEST_CASE("a plan names its cases stably and shares one settled bed among the speeds", "[sweep]") {
  const fs::path dir = test::tiny_sweep_dir("plan");
  const SweepPlan plan = make_plan(read_sweep_file((dir / "tiny.toml").string()), 2);
  REQUIRE(plan.beds == 2);
  REQUIRE(plan.cases() == 4);
  CHECK(plan.tasks[0].name == "cohesion=0");
  CHECK(plan.tasks[1].name == "cohesion=5");
  CHECK(plan.tasks[0].folder == "beds/cohesion=0");
  CHECK(plan.tasks[2].name == "cohesion=0_rpm=300");
  CHECK(plan.tasks[5].name == "cohesion=5_rpm=600");
  CHECK(plan.tasks[5].folder == "cases/cohesion=5_rpm=600");
  CHECK(plan.tasks[2].bed == 0);
  CHECK(plan.tasks[4].bed == 1);
  CHECK(plan.tasks[1].runs == std::vector<int>{4, 5});
  // the bed fills and settles, writes settled.h5 and stops; cases checkpoint
  CHECK_THAT(plan.tasks[0].scene_text, Contains("checkpoint_at_settle = true"));
  CHECK_THAT(plan.tasks[0].scene_text, !Contains("[measure]"));
  CHECK_THAT(plan.tasks[5].scene_text, Contains("rpm = 600"));
  CHECK_THAT(plan.tasks[5].scene_text, Contains("checkpoint_interval = 0.01"));
  CHECK_THAT(plan.tasks[5].scene_text, Contains("duration = 0.1"));
  CHECK(plan.tasks[5].work > 0);
  // the same file gives the same plan
  CHECK(make_plan(read_sweep_file((dir / "tiny.toml").string()), 1).hash == plan.hash);

  // without shared beds every case fills its own
  std::ofstream(dir / "own.toml") << test::tiny_sweep_text() << "";
  std::string own = test::tiny_sweep_text();
  own.insert(own.find("[set]"), "share_beds = false\n");
  std::ofstream(dir / "own.toml") << own;
  const SweepPlan alone = make_plan(read_sweep_file((dir / "own.toml").string()), 2);
  CHECK(alone.beds == 0);
  CHECK(alone.tasks[0].bed == -1);
}

TEST_CASE("summary.json is read back with its strings, numbers and nulls", "[sweep]") {
  const RunSummaryFile s = RunSummaryFile::parse(
      "{\n  \"status\": \"completed\",\n  \"message\": \"a \\\"quoted\\\" word\",\n"
      "  \"mean_drive_torque_N_m\": null,\n  \"steady_period_s\": [0.1, 0.2],\n"
      "  \"wall_time_s\": 12.5,\n  \"plots\": []\n}\n");
  CHECK(s.completed());
  CHECK(s.text("message") == "a \"quoted\" word");
  CHECK(std::isnan(s.number("mean_drive_torque_N_m")));
  CHECK(s.number("wall_time_s") == 12.5);
  CHECK(s.text("steady_period_s") == "[0.1,0.2]");
  CHECK(std::isnan(s.number("absent")));
}
