// `screwdem judge` on a plain run's folder (a `screwdem run --out`, which
// keeps no scene.toml beside its results): the scene comes from the run's
// own record (/scene/source), and the verdict is the one the scene file
// gives; another scene is warned of, a folder without its record or without
// a completed run refused by name.
#include <catch2/catch.hpp>
#include <fstream>

#include "sweep_support.h"

using namespace screwdem::test;
using Catch::Matchers::Contains;

TEST_CASE("screwdem judge reads a plain run's scene from its record", "[judge]") {
  const fs::path dir = tiny_sweep_dir("judge");
  const fs::path scene = dir / "tiny-feeder.toml";
  REQUIRE(wait_command(start_command({SCREWDEM_CLI, "run", scene.string(), "--out",
                                      (dir / "run").string(), "--threads", "1", "--quiet"},
                                     dir / "run.log"),
                       120) == 0);
  REQUIRE_FALSE(fs::exists(dir / "run" / "scene.toml"));
  // the folder moved, and its scene file gone: only the record is left
  fs::rename(dir / "run", dir / "moved");
  fs::rename(scene, dir / "elsewhere.toml");
  REQUIRE(wait_command(start_command({SCREWDEM_CLI, "judge", (dir / "moved").string()},
                                     dir / "judge.log"),
                       60) == 0);
  const std::string log = slurp(dir / "judge.log");
  INFO(log);
  CHECK_THAT(log, Contains("bed above the screw at the end"));
  const std::string from_record = slurp(dir / "moved" / "judgement.json");
  CHECK_THAT(from_record, Contains("\"regime\": \""));
  // the same verdict as from the scene file
  REQUIRE(wait_command(start_command({SCREWDEM_CLI, "judge", (dir / "moved").string(), "--scene",
                                      (dir / "elsewhere.toml").string()},
                                     dir / "judge-scene.log"),
                       60) == 0);
  CHECK(slurp(dir / "moved" / "judgement.json") == from_record);

  // another scene is said to be one, and its verdict is by its own geometry
  std::string other = slurp(dir / "elsewhere.toml");
  other.replace(other.find("rpm = 600"), 9, "rpm = 300");
  std::ofstream(dir / "other.toml") << other;
  REQUIRE(wait_command(start_command({SCREWDEM_CLI, "judge", (dir / "moved").string(), "--scene",
                                      (dir / "other.toml").string()},
                                     dir / "judge-other.log"),
                       60) == 0);
  CHECK_THAT(slurp(dir / "judge-other.log"),
             Contains("warning: ") && Contains("other.toml resolves to other values"));
  // a record of another run copied in is refused: the counts disagree
  // (here the summary's count is made another run's)
  {
    std::string summary = slurp(dir / "moved" / "summary.json");
    const auto at = summary.find("\"discharged\": ");
    REQUIRE(at != std::string::npos);
    const auto end = summary.find_first_of(",\n}", at);
    summary.replace(at, end - at, "\"discharged\": 999999");
    std::ofstream(dir / "moved" / "summary.json") << summary;
  }
  CHECK(wait_command(start_command({SCREWDEM_CLI, "judge", (dir / "moved").string()},
                                   dir / "judge-foreign.log"),
                     60) == 1);
  CHECK_THAT(slurp(dir / "judge-foreign.log"),
             Contains("where summary.json counts 999999: the HDF5 file is not this run's"));

  // without its record beside it no other run's file is judged
  fs::remove(dir / "moved" / "tiny-feeder.h5");
  CHECK(wait_command(start_command({SCREWDEM_CLI, "judge", (dir / "moved").string()},
                                   dir / "judge-no-record.log"),
                     60) == 1);
  CHECK_THAT(slurp(dir / "judge-no-record.log"), Contains("no tiny-feeder.h5 beside summary.json"));

  // a folder that holds no completed run
  fs::create_directories(dir / "empty");
  CHECK(wait_command(start_command({SCREWDEM_CLI, "judge", (dir / "empty").string()},
                                   dir / "empty.log"),
                     60) == 1);
  CHECK_THAT(slurp(dir / "empty.log"), Contains("screwdem: error: ") &&
                                          Contains("empty: not a completed run"));
  CHECK(wait_command(start_command({SCREWDEM_CLI, "judge", (dir / "none").string()},
                                   dir / "none.log"),
                     60) == 1);
  CHECK_THAT(slurp(dir / "none.log"), Contains("none: no such folder, expected a run's folder"));
}
