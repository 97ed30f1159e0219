// A run that fails of itself fails loudly: particles lost beyond [run]
// max_lost_fraction, or lost at all under a time step forced past its limit,
// end the run with status "failed" in summary.json, the reason, and exit
// status 3 from the command line; each exit status of COMMON's convention
// through the real binary.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/run_checks.h"
#include "app/run_summary_file.h"
#include "support.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// 200 particles dropped into a closed box
const std::string kBin = test::dropped_bin("0.01");

// the same particles with no walls at all: every one falls out of the domain
const std::string kNoFloor =
    "[domain]\nmin = [0, 0, 0]\nmax = [0.03, 0.03, 0.06]\n"
    "[[fill]]\ntype = \"p\"\nregion = { min = [0.002, 0.002, 0.01], max = [0.028, 0.028, 0.05] }\ncount = 200\n"
    "[output]\nsnapshot_interval = 0.01\nseries_interval = 0.001\n";

std::string slurp(const fs::path& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

struct Cli {
  int status = -1;     // exit status (-1: killed)
  std::string output;  // stdout and stderr
};

// `screwdem ARGS...` to its end, its output captured
Cli run_cli(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stdout)) _exit(126);
    dup2(fileno(stdout), STDERR_FILENO);
    std::vector<std::string> all = {SCREWDEM_CLI};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : all) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(SCREWDEM_CLI, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(log)};
}

// write the scene into a fresh folder and run it there
Cli run_scene(const std::string& name, const std::string& extra) {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "run-checks" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  test::TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  std::ofstream(dir / "scene.toml") << test::scene_text(fx, extra);
  return run_cli({"run", (dir / "scene.toml").string(), "--out", (dir / "out").string(),
                  "--threads", "1", "--quiet"},
                 dir / "log");
}

RunSummaryFile summary_of(const std::string& name) {
  const fs::path path =
      fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "run-checks" / name / "out" / "summary.json";
  const std::optional<RunSummaryFile> s = RunSummaryFile::read(path.string());
  REQUIRE(s);
  return *s;
}

}  // namespace

TEST_CASE("a forced time step that loses particles fails the run with exit status 3",
          "[run_checks]") {
  // 1e-4 s is 3.7 times the limit 0.5 x Rayleigh time (2.7e-5 s) of 4 mm
  // glass: particles tunnel through the walls within 0.05 s
  const Cli cli = run_scene("forced", kBin +
                                          "[time_step]\nvalue = 1.0e-4\nforce = true\n"
                                          "[run]\nduration = 0.05\n");
  INFO(cli.output);
  CHECK(cli.status == 3);
  CHECK_THAT(cli.output, Contains("run failed") && Contains("forced past its stable limit"));
  const RunSummaryFile s = summary_of("forced");
  CHECK(s.text("status") == "failed");
  CHECK_THAT(s.text("message"), Contains("were lost") && Contains("[time_step] force = true"));
  // it stops at the first loss: far fewer than the 166 the whole run loses
  CHECK(s.number("lost") >= 1);
  CHECK(s.number("lost") < 20);
}

TEST_CASE("a step of 1e-2 s names the losses, not an internal message", "[run_checks]") {
  // the series every step: an interval below the step is refused
  std::string bin = kBin;
  const std::string series = "series_interval = 0.001";
  bin.replace(bin.find(series), series.size(), "series_interval = 0.01");
  const Cli cli = run_scene("blow-up", bin +
                                           "[time_step]\nvalue = 1e-2\nforce = true\n"
                                           "[run]\nduration = 0.5\n");
  INFO(cli.output);
  CHECK(cli.status == 3);
  CHECK_THAT(cli.output, Contains("were lost"));
  CHECK(summary_of("blow-up").text("status") == "failed");
}

TEST_CASE("losses beyond [run] max_lost_fraction fail the run, and the key lifts the limit",
          "[run_checks]") {
  // a sound step: only the missing floor loses the particles
  const Cli lost = run_scene("no-floor", kNoFloor + "[run]\nduration = 0.2\n");
  INFO(lost.output);
  CHECK(lost.status == 3);
  const RunSummaryFile s = summary_of("no-floor");
  CHECK(s.text("status") == "failed");
  CHECK_THAT(s.text("message"), Contains("more than [run] max_lost_fraction = 0.01"));
  // stopped at the third particle lost (2 = 0.01 x 200 are allowed)
  CHECK(s.number("lost") == 3);

  const Cli allowed =
      run_scene("no-floor-allowed", kNoFloor + "[run]\nduration = 0.2\nmax_lost_fraction = 1\n");
  INFO(allowed.output);
  CHECK(allowed.status == 0);
  CHECK(summary_of("no-floor-allowed").text("status") == "completed");
  CHECK(summary_of("no-floor-allowed").number("lost") == 200);
}

TEST_CASE("the limit counts lost against inserted particles", "[run_checks]") {
  test::TestEffects fx;
  Scene scene = test::make_scene(fx, kBin + "[run]\nmax_lost_fraction = 0.1\n");
  State state;
  state.ledger.inserted = 100;
  state.ledger.lost = 10;
  CHECK(losses_beyond_limit(scene, state).empty());  // 10 of 100 is allowed
  state.ledger.lost = 11;
  CHECK_THAT(losses_beyond_limit(scene, state), Contains("11 of the 100 particles inserted"));
  CHECK_FALSE(time_step_forced_past_limit(scene));
  scene.time_step.force = true;
  scene.dt = scene.rayleigh_time;  // twice the limit
  CHECK(time_step_forced_past_limit(scene));
  state.ledger.lost = 1;
  CHECK_THAT(losses_beyond_limit(scene, state), Contains("forced past its stable limit"));
  state.ledger.lost = 0;
  CHECK(losses_beyond_limit(scene, state).empty());
}

TEST_CASE("exit status 1 for bad input and 2 for a bad command line", "[run_checks]") {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "run-checks" / "usage";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Cli missing = run_cli({"run", (dir / "missing.toml").string(), "--quiet"}, dir / "log1");
  CHECK(missing.status == 1);
  CHECK_THAT(missing.output, Contains("missing.toml"));
  const Cli usage = run_cli({"run", "--no-such-option"}, dir / "log2");
  CHECK(usage.status == 2);
  CHECK_THAT(usage.output, Contains("--no-such-option"));
  const Cli unknown = run_cli({"no-such-command"}, dir / "log3");
  CHECK(unknown.status == 2);
  CHECK_THAT(unknown.output, Contains("unknown command 'no-such-command'") && Contains("run, "));
  // a mistyped command with --help is not the top-level help with status 0
  const Cli mistyped = run_cli({"rnu", "--help"}, dir / "log5");
  CHECK(mistyped.status == 2);
  CHECK_THAT(mistyped.output, Contains("unknown command 'rnu'"));
  // --help lists the statuses
  const Cli help = run_cli({"run", "--help"}, dir / "log4");
  CHECK(help.status == 0);
  CHECK_THAT(help.output, Contains("Exit status: 0 completed") && Contains("4 interrupted"));
}

TEST_CASE("option values out of range are refused with status 2 before anything runs",
          "[run_checks]") {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "run-checks" / "ranges";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // each was taken before: -1 thread as 0, 100000 threads (a crash in the
  // OpenMP runtime for sdf check), case -1 as the whole sweep, a probe of
  // no turning judged an arch, a negative duration ignored
  const std::vector<std::pair<std::vector<std::string>, std::string>> refused = {
      {{"run", "--threads", "-1"}, "--threads: Value -1 not in range 0 to 1024"},
      {{"run", "--threads", "100000"}, "--threads: Value 100000 not in range"},
      {{"sdf", "check", "A", "--threads", "100000"}, "--threads"},
      {{"sweep", "missing.toml", "--case", "-1"}, "--case"},
      {{"sweep", "missing.toml", "--jobs", "-1"}, "--jobs"},
      {{"range", "A", "--duration", "0"}, "--duration: expected a number above 0, got 0"},
      {{"range", "A", "--rpm", "-600"}, "--rpm"},
      {{"range", "A", "--rpm", "1e6"}, "--rpm: expected a number in [1e-06, 100000]"},
      {{"export", "liggghts", "--duration", "-5"}, "--duration"},
      {{"export", "liggghts", "--wall-thickness", "-1"}, "--wall-thickness"},
      {{"export", "housing", "--facets-per-turn", "100000000"}, "--facets-per-turn"},
      {{"sdf", "check", "A", "--points", "4294967295"}, "--points"},
      {{"sdf", "check", "A", "--edge-angle", "nan"}, "--edge-angle: expected a number in [0, 180]"},
      {{"range", "A", "--high", "inf"}, "--high: expected a number in [0, 1e+06], got inf"},
      {{"screw", "info", "missing.stl", "--scale", "1e200"}, "--scale"},
      {{"range", "A", "--low", "10", "--high", "5"}, "--high: must be above --low"},
      {{"range", "A", "--set", "contact.sliding_friction=abc"}, "the value 'abc' is not a TOML value"},
      {{"sdf", "build", "A", "--out", "x.vdb", "--voxel", "0"}, "--voxel: expected a positive length"},
      {{"sdf", "build", "A", "--out", "x.vdb", "--band", "3mm,1mm,2mm"}, "two lengths at most"},
      {{"screw", "generate", "A", "--out", "x.stl", "--facets-per-turn", "0"}, "--facets-per-turn"},
      {{"bench", "scale", "--sizes", "abc"}, "--sizes: 'abc' is none of 4k, 16k, 50k, 100k"},
      // these crashed (a division by zero repeats or particles)
      {{"bench", "core", "--repeats", "0"}, "--repeats"},
      {{"bench", "core", "--particles", "0"}, "--particles"},
      {{"study", "skin", "--particles", "0"}, "--particles"},
      {{"export", "liggghts", "--outlet-interval", "0"}, "--outlet-interval"},
      // the range's own values come from its options
      {{"range", "A", "--set", "run.duration=0"}, "the range sets run.duration itself"},
      // these wrote NaN rows, ran for ever or exited 1 naming an internal key
      {{"study", "skin", "--skins", "nan"}, "--skins: expected a number in"},
      {{"study", "skin", "--time", "1e300"}, "--time: expected a number in [1e-06, 10]"},
      {{"study", "voxel", "A", "--overlaps", "nan"}, "--overlaps"},
      {{"study", "timestep", "--box-time", "nan"}, "--box-time"},
      {{"bench", "scale", "--cohesion", "nan"}, "--cohesion: expected a number in"},
      {{"bench", "scale", "--bed-threads", "0"}, "--bed-threads"},
      {{"screw", "generate", "A", "--out", "x.stl", "--radial-divisions", "0"}, "--radial-divisions"},
      {{"screw", "generate", "A", "--out", "x.stl", "--thickness-divisions", "0"},
       "--thickness-divisions"},
      {{"screw", "generate", "A", "--out", "x.stl", "--shaft-spacing", "-1"}, "--shaft-spacing"},
      {{"sdf", "check", "A", "--facets-per-turn", "0"}, "--facets-per-turn"},
      {{"sdf", "check", "A", "--margin", "-1mm"}, "--margin: expected a length of 0 or more"},
      {{"sdf", "check", "A", "--reach", "0"}, "--reach: expected a length above 0"}};
  int k = 0;
  for (const auto& [args, message] : refused) {
    const Cli r = run_cli(args, dir / ("log" + std::to_string(k++)));
    CAPTURE(args, r.output);
    CHECK(r.status == 2);
    CHECK_THAT(r.output, Contains(message));
  }
}

TEST_CASE("a sweep with a failed case exits with status 3", "[run_checks][sweep]") {
  const fs::path dir = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "run-checks" / "sweep";
  fs::remove_all(dir);
  fs::create_directories(dir);
  test::TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  // the second step is 3.7 times the limit: that case loses particles
  std::ofstream(dir / "bin.toml") << test::scene_text(
      fx, kBin + "[time_step]\nvalue = 1.0e-5\nforce = true\n[run]\nduration = 0.05\n");
  std::ofstream(dir / "steps.toml")
      << "[sweep]\nbase = \"bin.toml\"\n[parameters]\n\"time_step.value\" = [1.0e-5, 1.0e-4]\n";
  const Cli cli = run_cli({"sweep", (dir / "steps.toml").string(), "--out", (dir / "out").string(),
                           "--quiet", "--jobs", "1", "--threads", "1"},
                          dir / "log");
  INFO(cli.output);
  CHECK(cli.status == 3);
  CHECK_THAT(cli.output, Contains("1 failed"));
  CHECK_THAT(cli.output, Contains("forced past its stable limit"));
}
