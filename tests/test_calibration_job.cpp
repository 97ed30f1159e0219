// `screwdem calibrate` end to end on the shipped tiny example: three
// particles thrown along a floor, whose resting distance measures the
// rolling friction (data/calibration/roll.toml). The target was made with
// mu_r = 0.3; from a start of 0.1 the fit must come back within 0.01 (its
// linearised standard error for a 0.5 mm uncertainty is about 0.004). A
// second run replays every round from disk without running a probe, and
// one stopped by SIGTERM part way continues from the probes it finished.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "app/calibration_file.h"
#include "app/calibration_job.h"
#include "sweep_support.h"

using namespace screwdem;
using namespace screwdem::test;

TEST_CASE("calibrate recovers a known rolling friction through the command line",
          "[calibration][cli]") {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "calibration" / "roll";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file =
      std::string(SCREWDEM_SOURCE_DIR) + "/data/calibration/roll-rolling-friction.toml";
  const std::vector<std::string> args = {SCREWDEM_CLI, "calibrate", file, "--out",
                                         (dir / "out").string(), "--quiet", "--jobs", "2"};
  REQUIRE(wait_command(start_command(args, dir / "first.log"), 120) == 0);
  const std::string json = slurp(dir / "out" / "calibration.json");
  const double fitted = summary_value(json, "parameters[0].fitted");
  INFO(slurp(dir / "first.log"));
  CHECK(std::abs(fitted - 0.3) < 0.01);
  CHECK(summary_value(json, "parameters[0].start") == 0.1);
  CHECK(json.find("\"converged\": true") != std::string::npos);
  CHECK(json.find("\"identifiable\": true") != std::string::npos);
  // the sensitivity: the distance falls with rolling friction
  CHECK(summary_value(json, "targets[0].jacobian[0]") < 0);
  const std::string report = slurp(dir / "out" / "calibration.md");
  CHECK(report.find("d/d mu_r") != std::string::npos);
  CHECK(report.find("| 0 | centre (accepted) | 0.1 |") != std::string::npos);

  // again: every probe is finished on disk, so nothing runs and the answer is
  // the same (the first call started each of its probes)
  CHECK(count_of(slurp(dir / "first.log"), ": starting") >= 3);
  REQUIRE(wait_command(start_command(args, dir / "second.log"), 60) == 0);
  const std::string second = slurp(dir / "second.log");
  CHECK(second.find("starting") == std::string::npos);
  CHECK(slurp(dir / "out" / "calibration.json") == json);
}

TEST_CASE("calibrate reads nested summary keys and array elements", "[calibration]") {
  const std::string text =
      R"({"status": "completed", "bulk": {"density_kg_per_m3": 1450.5}, "centre_of_mass_m": [1, 2, 3.5], "regime": "x"})";
  CHECK(summary_value(text, "bulk.density_kg_per_m3") == 1450.5);
  CHECK(summary_value(text, "centre_of_mass_m[2]") == 3.5);
  CHECK(std::isnan(summary_value(text, "centre_of_mass_m[3]")));
  CHECK(std::isnan(summary_value(text, "regime")));
  CHECK(std::isnan(summary_value(text, "bulk.missing")));
}

TEST_CASE("calibrate refuses a target key or a parameter the probes cannot have",
          "[calibration][cli]") {
  // a misspelt key once gave a report of dashes and nulls, and exit status 0
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "calibration" / "bad-key";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path source = fs::path(SCREWDEM_SOURCE_DIR) / "data" / "calibration";
  fs::copy_file(source / "roll.toml", dir / "roll.toml");
  std::string text = slurp(source / "roll-rolling-friction.toml");
  text.replace(text.find("key = \"centre_of_mass_m[0]\""), 27, "key = \"centre_of_mass[0]\"");
  text.replace(text.find("rounds = 10"), 11, "rounds = 1");
  std::ofstream(dir / "bad.toml") << text;
  const std::vector<std::string> args = {SCREWDEM_CLI, "calibrate", (dir / "bad.toml").string(),
                                         "--out", (dir / "out").string(), "--quiet"};
  CHECK(wait_command(start_command(args, dir / "log"), 120) == 1);
  const std::string log = slurp(dir / "log");
  CHECK_THAT(log.c_str(), Catch::Matchers::Contains(
                              "bad.toml: targets: key \"centre_of_mass[0]\" names no number in") &&
                              Catch::Matchers::Contains(" centre_of_mass_m[i] "));

  // a parameter the scene refuses is named in the user's file, not only in the probe sweep
  std::string bad_parameter = slurp(source / "roll-rolling-friction.toml");
  bad_parameter.replace(bad_parameter.find("key = \"contact.rolling_friction\""), 32,
                        "key = \"contact.rolling_frction\"");
  std::ofstream(dir / "bad-parameter.toml") << bad_parameter;
  CHECK(wait_command(start_command({SCREWDEM_CLI, "calibrate", (dir / "bad-parameter.toml").string(),
                                    "--out", (dir / "out2").string(), "--quiet"},
                                   dir / "log2"),
                     60) == 1);
  CHECK_THAT(slurp(dir / "log2").c_str(),
             Catch::Matchers::Contains("bad-parameter.toml: scene 'roll'") &&
                 Catch::Matchers::Contains("unknown key 'contact.rolling_frction'"));
  // the same parameter twice, named at its line
  std::string twice = slurp(source / "roll-rolling-friction.toml");
  const std::string block = twice.substr(twice.find("[[parameters]]"));
  std::ofstream(dir / "twice.toml") << twice + "\n" + block;
  CHECK_THROWS_WITH(read_calibration_file("/dev/zero"),
                    Catch::Matchers::Contains("/dev/zero: more than 512 MiB"));
  CHECK_THROWS_WITH(read_calibration_file((dir / "twice.toml").string()),
                    Catch::Matchers::Contains("parameters[1].key: \"contact.rolling_friction\" "
                                              "is already a parameter"));
  // an uncertainty or a step of 1e-300 gave a null chi^2 and parameters
  // "not identifiable"
  std::string tight = slurp(source / "roll-rolling-friction.toml");
  const auto at = tight.find("uncertainty = ");
  REQUIRE(at != std::string::npos);
  tight.replace(at, tight.find('\n', at) - at, "uncertainty = 1e-300");
  std::ofstream(dir / "tight.toml") << tight;
  CHECK_THROWS_WITH(read_calibration_file((dir / "tight.toml").string()),
                    Catch::Matchers::Contains("targets[0].uncertainty: expected at least 1e-6 of "
                                              "|value|"));
  std::string tiny_step = slurp(source / "roll-rolling-friction.toml");
  tiny_step.replace(tiny_step.find("step = 0.01"), 11, "step = 1e-300");
  std::ofstream(dir / "tiny-step.toml") << tiny_step;
  CHECK_THROWS_WITH(read_calibration_file((dir / "tiny-step.toml").string()),
                    Catch::Matchers::Contains("parameters[0].step: expected 0 (the default step) "
                                              "or at least 1e-6 of max - min"));
}

TEST_CASE("calibrate stopped by SIGTERM continues from its finished probes", "[calibration][cli]") {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "calibration" / "stopped";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file =
      std::string(SCREWDEM_SOURCE_DIR) + "/data/calibration/roll-rolling-friction.toml";
  const std::vector<std::string> args = {SCREWDEM_CLI, "calibrate", file, "--out",
                                         (dir / "out").string(), "--quiet", "--jobs", "1"};
  const pid_t pid = start_command(args, dir / "first.log");
  // stop it once the second round has begun (more than one round's probes exist)
  const fs::path cases = dir / "out" / "cases";
  bool second_round = false;
  for (int i = 0; i < 3000 && !second_round; ++i) {
    std::size_t n = 0;
    if (fs::is_directory(cases))
      for (auto it = fs::directory_iterator(cases); it != fs::directory_iterator(); ++it) ++n;
    second_round = n > 3;
    if (!second_round) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  REQUIRE(second_round);  // else the stop below would test nothing
  kill(-pid, SIGTERM);
  const int first = wait_command(pid, 60);
  INFO(slurp(dir / "first.log"));
  // 4: stopped, with the fit unfinished (15 probes take far longer than the
  // 10 ms from the fourth probe's folder to the signal)
  REQUIRE(first == 4);
  CHECK(slurp(dir / "out" / "calibration.json").find("\"converged\": true") == std::string::npos);
  REQUIRE(wait_command(start_command(args, dir / "second.log"), 120) == 0);
  const std::string json = slurp(dir / "out" / "calibration.json");
  CHECK(std::abs(summary_value(json, "parameters[0].fitted") - 0.3) < 0.01);
  // it went on: the probes left ran, the first round's finished ones did not
  const std::string second = slurp(dir / "second.log");
  CHECK(count_of(second, ": starting") >= 1);
  CHECK(second.find("roll_mu_r=0.1: starting") == std::string::npos);
  CHECK(second.find("roll_mu_r=0.11: starting") == std::string::npos);
  CHECK(count_of(second, ": starting") < 15);  // of the 15 probes a whole fit runs
}
