// `screwdem range` end to end on the tiny feeder: probes run as a sweep,
// each judged by the protocol, the answer printed with its evidence, and a
// second call continues from the finished probes; the same under mpirun
// with two ranks, and a worker rank's rounds on a constructed channel.
#include <catch2/catch.hpp>
#include <deque>
#include <fstream>

#include "app/rank_channel.h"
#include "app/sweep_file.h"
#include "app/sweep_plan.h"
#include "app/sweep_runner.h"
#include "sweep_support.h"

using namespace screwdem;
using namespace screwdem::test;
using Catch::Matchers::Contains;

TEST_CASE("screwdem range refuses a base scene without a feeder", "[range]") {
  // the protocol's [feeder] keys once turned a pour into the study's full feeder
  const fs::path dir = tiny_sweep_dir("range-no-feeder");
  std::ofstream(dir / "pour.toml") << "[scene]\nname = \"pour\"\n";
  const std::vector<std::string> range = {SCREWDEM_CLI, "range", "A", "--base",
                                          (dir / "pour.toml").string(), "--out",
                                          (dir / "out").string(), "--quiet"};
  CHECK(wait_command(start_command(range, dir / "log"), 60) == 1);
  CHECK_THAT(slurp(dir / "log"), Contains("pour.toml: the working range needs a feeder scene"));
  CHECK_FALSE(fs::exists(dir / "out" / "cases"));
}

TEST_CASE("screwdem range prints a working range with its evidence and resumes", "[range]") {
  const fs::path dir = tiny_sweep_dir("range");
  const fs::path out = dir / "out";
  // two probes a round at the ends, then the middle: a coarse search
  const std::vector<std::string> range = {
      SCREWDEM_CLI, "range",      "A",          "--base",       (dir / "tiny-feeder.toml").string(),
      "--low",      "0",          "--high",     "40",           "--resolution",
      "20",         "--duration", "0.3",        "--jobs",       "2",
      "--threads",  "1",          "--quiet",    "--out",        out.string(),
      "--set",      "measure.arch_time=0.1",    "--set",        "measure.steady_after=0.05"};
  REQUIRE(wait_command(start_command(range, dir / "first.log"), 300) == 0);
  const std::string log = slurp(dir / "first.log");
  INFO(log);
  CHECK_THAT(log, Contains("screw A at 600 rpm: "));
  CHECK_THAT(log, Contains("evidence ("));
  // both ends were probed and judged by name
  CHECK_THAT(log, Contains("k =     0 |mg|"));
  CHECK_THAT(log, Contains("k =    40 |mg|"));
  for (const char* k : {"0", "40"}) {
    const fs::path probe = out / "cases" / (std::string("cohesion=") + k);
    CHECK(fs::exists(probe / "judgement.json"));
    CHECK(fs::exists(probe / "arch.png"));
    CHECK(fs::exists(probe / "spectrum.png"));
    // the protocol's settings reached the probe's scene
    const std::string scene = slurp(probe / "scene.toml");
    CHECK_THAT(scene, Contains("refill = false"));
  }
  const std::string json = slurp(out / "range.json");
  CHECK_THAT(json, Contains("\"done\": true"));
  CHECK_THAT(json, Contains("\"probes\": ["));
  // the answer is the probes' judgements: each end's regime in range.json is
  // the one its judgement.json gives, and the bracket follows from them
  const auto regime_of = [](const std::string& text, std::size_t from) {
    const std::string key = "\"regime\": \"";
    const std::size_t at = text.find(key, from) + key.size();
    return text.substr(at, text.find('"', at) - at);
  };
  std::string regime[2];
  for (int e = 0; e < 2; ++e) {
    const std::string k = e == 0 ? "0" : "40";
    regime[e] = regime_of(slurp(out / "cases" / ("cohesion=" + k) / "judgement.json"), 0);
    CAPTURE(k, regime[e]);
    CHECK(regime_of(json, json.find("\"cohesion\": " + k + ".0,")) == regime[e]);
  }
  // no cohesion flows in any bin (this tiny one runs empty within 0.15 s)
  CHECK(regime[0] != "stable arch");
  if (regime[1] != "stable arch") {
    // no arch at the top either: the range reaches it
    CHECK_THAT(json, Contains("\"flows_up_to\": 40.0"));
    CHECK_THAT(json, Contains("\"arch_from\": -1.0"));
    CHECK_THAT(log, Contains("flows at every cohesion probed, up to k = 40 |mg|"));
  } else {
    // an arch at the top: a bracket of the resolution, 20 |mg|, between the ends
    CHECK_THAT(log, Contains("(bracket 20 |mg|)"));
  }

  // a second call runs nothing new and gives the same answer
  REQUIRE(wait_command(start_command(range, dir / "second.log"), 120) == 0);
  const std::string again = slurp(dir / "second.log");
  CHECK(count_of(again, "start ") == 0);
  CHECK(slurp(out / "range.json") == json);
}

TEST_CASE("every feeder run's summary carries the protocol's regime and the designer's figures",
          "[range]") {
  const fs::path dir = tiny_sweep_dir("run-figures");
  const fs::path out = dir / "run";
  const std::vector<std::string> run = {SCREWDEM_CLI, "run", (dir / "tiny-feeder.toml").string(),
                                        "--out", out.string(), "--threads", "1"};
  REQUIRE(wait_command(start_command(run, dir / "run.log"), 300) == 0);
  const std::string summary = slurp(out / "summary.json");
  INFO(summary);
  // the regime is the protocol's: this shallow bin empties within the run
  CHECK_THAT(summary, Contains("\"regime\": \"bin emptied\""));
  for (const char* key : {"\"bed_over_screw_at_end\": ", "\"empty_bin_level\": 180",
                          "\"cv_blade_pass\": ", "\"blade_pass_frequency_hz\": 10.0",
                          "\"volumetric_efficiency\": 0.", "\"specific_drive_energy_J_per_kg\": "})
    CHECK_THAT(summary, Contains(key));
  CHECK_THAT(summary, !Contains("\"volumetric_efficiency\": null"));
  CHECK_THAT(summary, !Contains("\"specific_drive_energy_J_per_kg\": null"));
  CHECK(fs::exists(out / "arch.png"));
  CHECK(fs::exists(out / "spectrum.png"));
}

TEST_CASE("under mpirun -n 2 screwdem range runs each round's probes across the ranks",
          "[range][mpi]") {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) {
    WARN("mpirun is not installed (Debian: openmpi-bin): the MPI range search is not tested");
    return;
  }
  const fs::path dir = tiny_sweep_dir("range-mpi");
  const fs::path out = dir / "out";
  std::vector<std::string> mpirun = {"mpirun", "--allow-run-as-root", "--oversubscribe", "-n",
                                     "2"};
#if defined(__SANITIZE_ADDRESS__)
  // Open MPI's own leaks at MPI_Finalize (as in the MPI sweep's test)
  mpirun.insert(mpirun.end(), {"-x", "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"});
#endif
  const auto range = [&](const char* high) {
    std::vector<std::string> args = mpirun;
    args.insert(args.end(),
                {SCREWDEM_CLI, "range", "A", "--base", (dir / "tiny-feeder.toml").string(),
                 "--low", "0", "--high", high, "--resolution", "20", "--duration", "0.3",
                 "--threads", "1", "--quiet", "--out", out.string(), "--set",
                 "measure.arch_time=0.1", "--set", "measure.steady_after=0.05"});
    return args;
  };
  // one probe a round by default, but two ranks: the first round's two ends
  // run one on each rank
  const int rc = wait_command(start_command(range("40"), dir / "first.log"), 180);
  const std::string log = slurp(dir / "first.log");
  INFO(log);
  if (rc != 0 && log.find("built without MPI") != std::string::npos) {
    WARN("this screwdem was built without MPI: the MPI range search is not tested");
    return;
  }
  REQUIRE(rc == 0);
  CHECK_THAT(log, Contains("next k = 40, 0 |mg|"));
  CHECK_THAT(log, Contains("2 MPI ranks"));
  CHECK_THAT(log, Contains("[rank 0]"));
  CHECK_THAT(log, Contains("[rank 1]"));
  CHECK(count_of(log, "screw A at 600 rpm: ") == 1);  // rank 0 alone reports
  for (const char* k : {"0", "40"})
    CHECK(fs::exists(out / "cases" / (std::string("cohesion=") + k) / "judgement.json"));

  // continued with a higher bound: a round of one probe, the other rank idle
  // in it, and every rank told when the search is over
  REQUIRE(wait_command(start_command(range("80"), dir / "second.log"), 180) == 0);
  const std::string again = slurp(dir / "second.log");
  INFO(again);
  CHECK_THAT(again, Contains("2 probes done"));
  CHECK_THAT(again, Contains("next k = 80 |mg|"));
  CHECK(count_of(again, "start  case") == 1);
  CHECK(fs::exists(out / "cases" / "cohesion=80" / "judgement.json"));
  CHECK_THAT(slurp(out / "range.json"), Contains("\"done\": true"));
}

namespace {

// the messages a rank would receive, in order, and those it sent
class QueuedChannel final : public RankChannel {
 public:
  std::deque<RankMessage> inbox;
  std::vector<RankMessage> sent;
  int rank() const override { return 1; }
  int size() const override { return 2; }
  int local_size() const override { return 2; }
  void send(int, const RankMessage& m) override { sent.push_back(m); }
  std::optional<RankMessage> poll() override {
    if (inbox.empty()) return std::nullopt;
    RankMessage m = inbox.front();
    inbox.pop_front();
    return m;
  }
  [[noreturn]] void abort(int code) override { std::_Exit(code); }
};

}  // namespace

TEST_CASE("a sweep worker leaves the messages after stop for the next round", "[range][mpi]") {
  const fs::path dir = tiny_sweep_dir("worker-stop");
  const SweepPlan plan = make_plan(read_sweep_file((dir / "tiny.toml").string()), 1);
  SweepRunOptions o;
  o.out = (dir / "out").string();
  o.screwdem = SCREWDEM_CLI;
  QueuedChannel channel;
  // rank 0 ends this round and at once sends the next one's sweep file
  channel.inbox.push_back({0, "stop", -1, ""});
  channel.inbox.push_back({0, "round", -1, "[sweep]\n"});
  run_sweep_worker(plan, o, channel);
  REQUIRE(channel.sent.size() == 1);
  CHECK(channel.sent[0].kind == "hello");
  REQUIRE(channel.inbox.size() == 1);
  CHECK(channel.inbox.front().kind == "round");
}
