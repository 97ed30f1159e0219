// The main job end to end: HDF5 series and snapshots, XDMF, summary, and a
// run stopped by SIGTERM or killed by SIGKILL keeps what it wrote.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "io/hdf5_file.h"
#include "app/run_job.h"
#include "app/run_summary_file.h"
#include "support.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// 200 particles dropped into a closed box
const std::string kBin = test::dropped_bin("0.005");

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("a run writes series, snapshots, scene, XDMF and summary", "[run_job]") {
  test::TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  const Scene scene = test::make_scene(fx, kBin + "[run]\nduration = 0.02\n");
  RunOptions o;
  o.out_dir = fresh_dir("run_job").string();
  o.progress = false;
  const RunSummary r = run_job(scene, o);
  CHECK(r.status == RunStatus::completed);
  CHECK(r.particles == 200);
  CHECK(r.simulated_time == Approx(0.02).margin(2 * scene.dt));

  h5::Handle f = h5::open_file(r.h5_path);
  const auto time = h5::read_doubles(f.id(), "/series/time");
  const auto particles = h5::read_doubles(f.id(), "/series/particles");
  CHECK(time.size() == particles.size());
  CHECK(time.size() >= 20);
  CHECK(time.back() == Approx(r.simulated_time));
  CHECK(particles.back() == 200);
  const auto snap_t = h5::read_doubles(f.id(), "/snapshots/time");
  const auto offset = h5::read_u64(f.id(), "/snapshots/offset");
  const auto count = h5::read_u64(f.id(), "/snapshots/count");
  REQUIRE(snap_t.size() == 5);  // 0, 0.005, ..., 0.02
  std::vector<std::size_t> shape;
  const auto pos = h5::read_doubles(f.id(), "/snapshots/position", &shape);
  REQUIRE(shape.size() == 2);
  CHECK(shape[1] == 3);
  CHECK(shape[0] == offset.back() + count.back());
  CHECK(h5::read_string(f.id(), "/scene/source") == scene.source_text);
  CHECK_THAT(h5::read_string(f.id(), "/scene/resolved"), Contains("rayleigh_fraction"));

  const std::string xmf = slurp(r.xdmf_path);
  CHECK_THAT(xmf, Contains("Polyvertex"));
  CHECK_THAT(xmf, Contains("test.h5:/frames/0/4/position</DataItem>"));
  CHECK_THAT(xmf, !Contains("HyperSlab"));
  // each snapshot's frame shows its rows of /snapshots, value for value
  for (std::size_t k = 0; k < snap_t.size(); ++k) {
    const std::string frame = "/frames/0/" + std::to_string(k);
    const auto view = h5::read_doubles(f.id(), frame + "/position");
    const auto first = pos.begin() + static_cast<std::ptrdiff_t>(3 * offset[k]);
    CHECK(std::equal(view.begin(), view.end(), first, first + static_cast<std::ptrdiff_t>(3 * count[k])));
    const auto index = h5::read_u32(f.id(), frame + "/index");
    REQUIRE(index.size() == count[k]);
    CHECK(index.back() == count[k] - 1);
  }
  CHECK_THAT(slurp(r.summary_path), Contains("\"status\": \"completed\""));
  // the stepping loop is a part of the job: its rate is the higher, its time the shorter
  CHECK(r.stepping_time > 0);
  CHECK(r.stepping_time <= r.wall_time);
  CHECK(r.stepping_particle_steps_per_second >= r.particle_steps_per_second);
  CHECK(r.rebuilds >= 1);
  CHECK_THAT(slurp(r.summary_path), Contains("\"stepping_particle_steps_per_second\": "));
  CHECK_THAT(slurp(r.summary_path), Contains("\"neighbour_rebuilds\": "));
  // the stage breakdown: the step's stages, timed inside the loop, take no
  // more than the loop did; the rest ("output") is the sampling and snapshots
  // this run writes; every stage is in summary.json
  const std::vector<std::string> stages = {"integrate", "bodies", "sinks_sources", "neighbours",
                                           "forces", "phases", "output"};
  REQUIRE(r.stage_times.size() == stages.size());
  double in_steps = 0;
  for (std::size_t k = 0; k + 1 < stages.size(); ++k) in_steps += r.stage_times[k].second;
  CHECK(in_steps <= r.stepping_time);
  CHECK(r.stage_times[4].second > 0);      // the forces
  CHECK(r.stage_times.back().second > 0);  // the output
  const std::string summary = slurp(r.summary_path);
  for (std::size_t k = 0; k < stages.size(); ++k) {
    CHECK(r.stage_times[k].first == stages[k]);
    CHECK_THAT(summary, Contains("\"" + stages[k] + "\": "));
  }
  // the stages in order, as an object of numbers read back by the JSON reader
  const std::optional<RunSummaryFile> read = RunSummaryFile::read(r.summary_path);
  REQUIRE(read);
  const std::string stage_json = read->text("stage_wall_time_s");
  CHECK(stage_json.rfind("{\"integrate\":", 0) == 0);
  std::size_t at = 0;
  for (const std::string& stage : stages) {
    const std::size_t found = stage_json.find("\"" + stage + "\":", at);
    CHECK(found != std::string::npos);
    if (found != std::string::npos) at = found;
  }
  CHECK(read->number("steps") == static_cast<double>(r.steps));
  CHECK(read->text("status") == "completed");
}

namespace {

// start `screwdem run` on a long scene; return its pid
pid_t start_cli(const fs::path& dir, const std::string& duration = "100.0") {
  test::TestEffects fx;
  fx.gravity = fx.damping = fx.friction = true;
  // snapshots far apart in wall time, so the kill lands between writes, as a
  // real kill mostly does (a kill inside a write is not what this tests)
  std::string scene = kBin + "[run]\nduration = " + duration + "\n";
  scene.replace(scene.find("snapshot_interval = 0.005"), 25, "snapshot_interval = 0.050");
  std::ofstream(dir / "long.toml") << test::scene_text(fx, scene);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string scene_file = (dir / "long.toml").string(), out = (dir / "out").string();
    execl(SCREWDEM_CLI, "screwdem", "run", scene_file.c_str(), "--out", out.c_str(), "--threads", "1",
          "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// wait until the run has written a few snapshots (the .xmf is rewritten at each)
void wait_for_snapshots(const fs::path& xmf, int snapshots) {
  for (int k = 0; k < 6000; ++k) {
    if (fs::exists(xmf)) {
      const std::string s = slurp(xmf.string());
      std::size_t n = 0, at = 0;
      while ((at = s.find("<Time ", at)) != std::string::npos) ++n, ++at;
      if (n >= static_cast<std::size_t>(snapshots)) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  FAIL("the run wrote no snapshots in 60 s");
}

}  // namespace

TEST_CASE("SIGTERM stops a run cleanly and SIGKILL loses nothing flushed", "[run_job]") {
  // the same run uninterrupted to 0.12 s: snapshots at 0, 0.05 and 0.1 s, as
  // an interrupted one must keep them (one thread: the same bits)
  const fs::path whole = fresh_dir("uninterrupted");
  const pid_t reference = start_cli(whole, "0.12");
  int reference_status = 0;
  waitpid(reference, &reference_status, 0);
  REQUIRE(WIFEXITED(reference_status));
  REQUIRE(WEXITSTATUS(reference_status) == 0);
  h5::Handle r = h5::open_file((whole / "out" / "test.h5").string());
  const auto reference_offset = h5::read_u64(r.id(), "/snapshots/offset");
  const auto reference_count = h5::read_u64(r.id(), "/snapshots/count");
  const auto reference_position = h5::read_doubles(r.id(), "/snapshots/position");
  REQUIRE(reference_offset.size() >= 3);
  for (int sig : {SIGTERM, SIGKILL}) {
    const fs::path dir = fresh_dir(sig == SIGTERM ? "sigterm" : "sigkill");
    const pid_t pid = start_cli(dir);
    wait_for_snapshots(dir / "out" / "test.xmf", 3);
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    INFO("signal " << sig);
    // the file opens and every snapshot it lists is readable
    h5::Handle f = h5::open_file((dir / "out" / "test.h5").string());
    const auto offset = h5::read_u64(f.id(), "/snapshots/offset");
    const auto count = h5::read_u64(f.id(), "/snapshots/count");
    std::vector<std::size_t> shape;
    const auto pos = h5::read_doubles(f.id(), "/snapshots/position", &shape);
    REQUIRE(offset.size() >= 3);
    REQUIRE(count.size() == offset.size());
    REQUIRE(shape.size() == 2);
    CHECK(shape[0] >= offset.back() + count.back());
    // and the first three snapshots are the uninterrupted run's, bit for bit
    for (std::size_t k = 0; k < 3; ++k) {
      INFO("snapshot " << k);
      REQUIRE(count[k] == reference_count[k]);
      REQUIRE(offset[k] == reference_offset[k]);
      const std::size_t from = 3 * offset[k], to = 3 * (offset[k] + count[k]);
      CHECK(std::equal(pos.begin() + static_cast<std::ptrdiff_t>(from),
                       pos.begin() + static_cast<std::ptrdiff_t>(to),
                       reference_position.begin() + static_cast<std::ptrdiff_t>(from)));
    }
    if (sig == SIGTERM) {
      CHECK(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 4);  // interrupted, not completed
      CHECK_THAT(slurp((dir / "out" / "summary.json").string()), Contains("\"status\": \"interrupted\""));
    }
  }
}
