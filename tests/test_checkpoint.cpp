// Checkpoints: a run stopped (in-process, by SIGTERM, by SIGKILL) and
// resumed is bitwise the uninterrupted run, a changed scene is refused, and
// a sweep starts each speed from one settled bed.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <limits>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "dem/neighbours.h"
#include "dem/simulation.h"
#include "io/checkpoint.h"
#include "io/hdf5_file.h"
#include "app/run_job.h"
#include "disk_support.h"
#include "file_damage.h"
#include "support.h"

using namespace screwdem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// 200 cohesive, frictional particles dropped into a bin with a floor slot
// over an outlet, a turning shaft in the middle; settles, then turns
struct BedScene {
  double rpm = 600;
  double duration = 0.06;    // s of the run phase
  double checkpoint = 0.01;  // s between checkpoints
  bool at_settle = false;
  std::string name = "bed";
  double sliding_friction = 0.3;
};

std::string bed_text(const BedScene& b) {
  test::TestEffects fx;
  fx.gravity = fx.damping = fx.friction = fx.rolling = fx.cohesion = true;
  const std::string extra =
      "[domain]\nmin = [-0.01, -0.01, -0.03]\nmax = [0.04, 0.04, 0.07]\n"
      "[contact]\ncohesion = 2\nsliding_friction = " +
      std::to_string(b.sliding_friction) +
      "\n"
      "[[walls]]\nname = \"bin\"\nmaterial = \"glass\"\nshape = \"box\"\nmin = [0, 0, 0]\nmax = "
      "[0.03, 0.03, 0.05]\n"
      "floor_slot = { x = [0.019, 0.029], y = [0.010, 0.020] }\n"
      "[[walls]]\nname = \"shaft\"\nmaterial = \"glass\"\nshape = \"solid_cylinder\"\n"
      "start = [0.015, 0.015, 0.0]\nend = [0.015, 0.015, 0.05]\nradius = 0.003\n"
      "motion = { type = \"rotation\", origin = [0.015, 0.015, 0], axis = [0, 0, 1], rpm = " +
      std::to_string(b.rpm) +
      " }\n"
      "[[fill]]\ntype = \"p\"\nregion = { min = [0.002, 0.002, 0.004], max = [0.028, 0.028, 0.046] "
      "}\ncount = 200\n"
      "[[outlets]]\nregion = { min = [-0.01, -0.01, -0.03], max = [0.04, 0.04, -0.006] }\n"
      "[run]\nduration = " +
      std::to_string(b.duration) +
      "\n"
      "[output]\nsnapshot_interval = 0.01\nseries_interval = 0.001\ncheckpoint_interval = " +
      std::to_string(b.checkpoint) +
      "\ncheckpoint_at_settle = " + (b.at_settle ? "true" : "false") + "\n";
  std::string s = test::scene_text(fx, extra);
  s.replace(s.find("name = \"test\""), 13, "name = \"" + b.name + "\"");
  s.replace(s.find("[settle]\nenabled = false\n"), 25,
            "[settle]\nmin_time = 0.02\nmax_time = 0.05\nkinetic_energy_per_particle = 2e-6\n");
  return s;
}

SceneSetup bed_setup(const BedScene& b) { return read_setup_text(bed_text(b), "bed.toml"); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::path(SCREWDEM_BINARY_DIR) / "test-output" / "checkpoint" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

RunOptions options(const fs::path& dir) {
  RunOptions o;
  o.out_dir = dir.string();
  o.threads = 1;
  o.progress = false;
  o.plots = false;
  return o;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// every byte of the state that a step reads or a result reports
void check_same_state(const State& a, const State& b) {
  CHECK(a.step == b.step);
  CHECK(a.time == b.time);
  CHECK(a.phase == b.phase);
  CHECK(a.phase_start == b.phase_start);
  CHECK(a.next_id == b.next_id);
  CHECK(a.rebuilds == b.rebuilds);
#define SCREWDEM_SAME_FIELD(type, name, unit, writer, snapshot) \
  {                                                             \
    INFO("particle field " #name);                              \
    CHECK(same_bits(a.particles.name, b.particles.name));       \
  }
  SCREWDEM_PARTICLE_FIELDS(SCREWDEM_SAME_FIELD)
#undef SCREWDEM_SAME_FIELD
  CHECK(a.ledger.inserted == b.ledger.inserted);
  CHECK(a.ledger.discharged == b.ledger.discharged);
  CHECK(a.ledger.lost == b.ledger.lost);
  REQUIRE(a.discharges.size() == b.discharges.size());
  for (std::size_t k = 0; k < a.discharges.size(); ++k) {
    CHECK(a.discharges[k].id == b.discharges[k].id);
    CHECK(a.discharges[k].time == b.discharges[k].time);
  }
  REQUIRE(a.poses.size() == b.poses.size());
  for (std::size_t k = 0; k < a.poses.size(); ++k) CHECK(a.poses[k].angle == b.poses[k].angle);
  CHECK(same_bits(a.pairs.partner, b.pairs.partner));
  CHECK(same_bits(a.pairs.history, b.pairs.history));
  CHECK(same_bits(a.walls.part, b.walls.part));
  CHECK(same_bits(a.walls.history, b.walls.history));
  std::ostringstream ra, rb;
  ra << a.rng;
  rb << b.rng;
  CHECK(ra.str() == rb.str());
}

// every growing dataset of two run files, value for value
void check_same_output(const std::string& a_path, const std::string& b_path) {
  h5::Handle a = h5::open_file(a_path), b = h5::open_file(b_path);
  for (const char* group : {"series", "snapshots", "discharges"}) {
    h5::Handle ga = h5::open_group(a.id(), group), gb = h5::open_group(b.id(), group);
    const std::vector<std::string> names = h5::children(ga.id());
    REQUIRE(names == h5::children(gb.id()));
    for (const std::string& n : names) {
      INFO(group << "/" << n);
      CHECK(same_bits(h5::read_doubles(ga.id(), n), h5::read_doubles(gb.id(), n)));
    }
  }
}

std::string slurp(const fs::path& path) {
  std::ifstream f(path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// `screwdem run SCENE --out DIR --threads 1 --quiet ARGS...`, not waited for;
// stderr goes to DIR.stderr
pid_t start_cli(const fs::path& scene, const fs::path& out,
                const std::vector<std::string>& args = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string err = out.string() + ".stderr";
    if (!std::freopen(err.c_str(), "w", stderr)) _exit(126);
    if (!std::freopen("/dev/null", "w", stdout)) _exit(126);
    std::vector<std::string> all = {"screwdem",  "run", scene.string(), "--out", out.string(),
                                    "--threads", "1",   "--quiet"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : all) argv.push_back(s.data());
    argv.push_back(nullptr);
    execv(SCREWDEM_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int run_cli(const fs::path& scene, const fs::path& out, const std::vector<std::string>& args = {}) {
  return wait_exit(start_cli(scene, out, args));
}

// wait until `file` exists (checkpoints appear whole, by rename)
void wait_for(const fs::path& file) {
  for (int k = 0; k < 6000; ++k) {
    if (fs::exists(file)) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  FAIL(file.string() + " did not appear in 60 s");
}

// wait until the .xmf (rewritten at each snapshot) lists `snapshots` snapshots
void wait_for_snapshots(const fs::path& xmf, int snapshots) {
  for (int k = 0; k < 60000; ++k) {
    if (fs::exists(xmf)) {
      const std::string s = slurp(xmf);
      std::size_t n = 0, at = 0;
      while ((at = s.find("<Time ", at)) != std::string::npos) ++n, ++at;
      if (n >= static_cast<std::size_t>(snapshots)) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  FAIL(xmf.string() + " did not list the snapshots in 60 s");
}

// the uninterrupted run: its output folder (with its final checkpoint)
fs::path reference_run(const std::string& name, const BedScene& b = {}) {
  const fs::path dir = fresh_dir(name);
  const RunSummary r = run_job(bed_setup(b), options(dir));
  REQUIRE(r.status == RunStatus::completed);
  REQUIRE(r.run_start > 0);
  REQUIRE(r.discharged > 0);
  return dir;
}

}  // namespace

TEST_CASE("a run stopped twice and resumed in-process is bitwise the uninterrupted run",
          "[checkpoint]") {
  const fs::path ref = reference_run("reference");
  const Checkpoint end = read_checkpoint((ref / "checkpoint.h5").string());
  const double run_start = end.job.run_start;

  const fs::path dir = fresh_dir("stopped");
  const SceneSetup setup = bed_setup({});
  RunOptions o = options(dir);
  // first in the settle phase, then with the shaft turning; both off the
  // sample grid, so the extra last rows of a stopped run must be cut
  for (double stop : {0.0153, run_start + 0.0205}) {
    o.stop_at_time = stop;
    const RunSummary r = run_job(setup, o);
    REQUIRE(r.status == RunStatus::interrupted);
    const Checkpoint c = read_checkpoint((dir / "checkpoint.h5").string());
    CHECK(c.kind == "final");
    CHECK(c.state.time == Approx(stop).margin(setup.scene.dt));
    o.resume = true;
  }
  {
    // the second stop is in the run phase, with sticking contacts on the turning shaft
    const Checkpoint c = read_checkpoint((dir / "checkpoint.h5").string());
    CHECK(c.state.phase == Phase::run);
    CHECK(c.state.poses[1].angle != 0);
    bool history = false;
    for (const Vec3& h : c.state.walls.history) history = history || !h.isZero(0.0);
    CHECK(history);
  }
  o.stop_at_time = -1;
  const RunSummary r = run_job(setup, o);
  CHECK(r.status == RunStatus::completed);
  CHECK(r.resumed_at > run_start);
  CHECK(r.run_start == run_start);
  CHECK(r.notes.empty());

  check_same_state(read_checkpoint((dir / "checkpoint.h5").string()).state, end.state);
  check_same_output((ref / "bed.h5").string(), (dir / "bed.h5").string());
  CHECK(slurp(dir / "bed.xmf") == slurp(ref / "bed.xmf"));
}

TEST_CASE("the CLI resumes a run stopped by SIGTERM, bitwise", "[checkpoint]") {
  const fs::path ref = reference_run("sigterm-reference");
  const fs::path dir = fresh_dir("sigterm");
  std::ofstream(dir / "bed.toml") << bed_text({});
  const pid_t pid = start_cli(dir / "bed.toml", dir / "out");
  wait_for(dir / "out" / "checkpoint.h5");
  kill(pid, SIGTERM);
  CHECK(wait_exit(pid) == 4);  // interrupted: resume with --resume
  CHECK_THAT(slurp(dir / "out" / "summary.json"), Contains("\"status\": \"interrupted\""));
  const Checkpoint stopped = read_checkpoint((dir / "out" / "checkpoint.h5").string());
  CHECK(stopped.kind == "final");

  REQUIRE(run_cli(dir / "bed.toml", dir / "out", {"--resume"}) == 0);
  CHECK_THAT(slurp(dir / "out" / "summary.json"), Contains("\"status\": \"completed\""));
  check_same_output((ref / "bed.h5").string(), (dir / "out" / "bed.h5").string());
  check_same_state(read_checkpoint((dir / "out" / "checkpoint.h5").string()).state,
                   read_checkpoint((ref / "checkpoint.h5").string()).state);
}

TEST_CASE("after SIGKILL the CLI resumes from the last periodic checkpoint, bitwise",
          "[checkpoint]") {
  // checkpoints every other snapshot, so rows and a snapshot follow the last one
  BedScene b;
  b.checkpoint = 0.02;
  const fs::path ref = reference_run("sigkill-reference", b);
  const fs::path dir = fresh_dir("sigkill");
  std::ofstream(dir / "bed.toml") << bed_text(b);
  const pid_t pid = start_cli(dir / "bed.toml", dir / "out");
  // kill just after the snapshot at 0.03 s is flushed (the .xmf follows each
  // flush), so the kill lands between writes, as a real kill mostly does
  wait_for_snapshots(dir / "out" / "bed.xmf", 4);
  kill(pid, SIGKILL);
  CHECK(wait_exit(pid) == -1);
  const Checkpoint killed = read_checkpoint((dir / "out" / "checkpoint.h5").string());
  CHECK(killed.kind == "periodic");
  {
    h5::Handle f = h5::open_file((dir / "out" / "bed.h5").string());
    CHECK(h5::read_doubles(f.id(), "/series/step").back() > static_cast<double>(killed.state.step));
  }

  REQUIRE(run_cli(dir / "bed.toml", dir / "out", {"--resume"}) == 0);
  const std::string err = slurp(dir / "out.stderr");
  INFO(err);
  CHECK_THAT(slurp(dir / "out" / "summary.json"), Contains("\"status\": \"completed\""));
  CHECK_THAT(err, !Contains("a new file starts"));
  check_same_output((ref / "bed.h5").string(), (dir / "out" / "bed.h5").string());
  check_same_state(read_checkpoint((dir / "out" / "checkpoint.h5").string()).state,
                   read_checkpoint((ref / "checkpoint.h5").string()).state);
}

TEST_CASE("resuming refuses another scene and a missing checkpoint, a lost HDF5 file starts anew",
          "[checkpoint]") {
  const fs::path dir = fresh_dir("refuse");
  RunOptions o = options(dir);
  o.stop_at_time = 0.005;
  REQUIRE(run_job(bed_setup({}), o).status == RunStatus::interrupted);
  o.stop_at_time = -1;
  o.resume = true;

  BedScene changed;
  changed.sliding_friction = 0.5;
  CHECK_THROWS_WITH(run_job(bed_setup(changed), o), Contains("another scene") &&
                                                        Contains("sliding_friction = 0.5") &&
                                                        Contains("--resume"));
  RunOptions missing = options(fresh_dir("refuse-missing"));
  missing.resume = true;
  CHECK_THROWS_WITH(run_job(bed_setup({}), missing),
                    Contains("checkpoint.h5: no checkpoint there"));

  // threads and checkpoint settings may change; a lost HDF5 file is started anew
  BedScene other_checkpoints;
  other_checkpoints.checkpoint = 0;
  fs::remove(dir / "bed.h5");
  o.stop_at_time = 0.01;
  o.threads = 2;
  const RunSummary r = run_job(bed_setup(other_checkpoints), o);
  CHECK(r.status == RunStatus::interrupted);
  REQUIRE(r.notes.size() == 2);
  CHECK_THAT(r.notes[0], Contains("written with 1 threads and this run uses 2"));
  CHECK_THAT(r.notes[1], Contains("a new file starts at the checkpoint"));
  h5::Handle f = h5::open_file((dir / "bed.h5").string());
  const auto time = h5::read_doubles(f.id(), "/series/time");
  REQUIRE(!time.empty());
  CHECK(time.front() == Approx(0.005).margin(1e-5));
}

TEST_CASE("run --from a settled bed runs another speed from the same bed", "[checkpoint]") {
  // the bed: fill and settle at 300 rpm, written as settled.h5
  BedScene slow;
  slow.rpm = 300;
  slow.duration = 0.002;
  slow.checkpoint = 0;
  slow.at_settle = true;
  const fs::path bed = fresh_dir("bed");
  REQUIRE(run_job(bed_setup(slow), options(bed)).status == RunStatus::completed);
  const Checkpoint settled = read_checkpoint((bed / "settled.h5").string());
  CHECK(settled.kind == "settled");
  CHECK(settled.state.phase == Phase::run);
  CHECK(settled.state.time == settled.state.phase_start);

  // 900 rpm for longer, from that bed, through the CLI
  BedScene fast;
  fast.rpm = 900;
  fast.duration = 0.02;
  fast.name = "fast";
  const fs::path dir = fresh_dir("from");
  std::ofstream(dir / "fast.toml") << bed_text(fast);
  REQUIRE(run_cli(dir / "fast.toml", dir / "out", {"--from", (bed / "settled.h5").string()}) == 0);
  CHECK_THAT(slurp(dir / "out" / "summary.json"), Contains("\"status\": \"completed\""));

  // its first snapshot is the settled bed
  h5::Handle f = h5::open_file((dir / "out" / "fast.h5").string());
  const auto count = h5::read_u64(f.id(), "/snapshots/count");
  const auto t = h5::read_doubles(f.id(), "/snapshots/time");
  REQUIRE(!count.empty());
  CHECK(t[0] == settled.state.time);
  const std::size_t n = settled.state.particles.size();
  REQUIRE(count[0] == n);
  const auto first = [&](const char* field, std::size_t width) {
    std::vector<double> v = h5::read_doubles(f.id(), std::string("/snapshots/") + field);
    v.resize(n * width);
    return v;
  };
  const auto flat = [](const std::vector<Vec3>& v) {
    std::vector<double> o;
    for (const Vec3& x : v) o.insert(o.end(), {x.x(), x.y(), x.z()});
    return o;
  };
  CHECK(same_bits(first("position", 3), flat(settled.state.particles.position)));
  CHECK(same_bits(first("velocity", 3), flat(settled.state.particles.velocity)));
  CHECK(same_bits(first("angular_velocity", 3), flat(settled.state.particles.angular_velocity)));

  // and it ends where a whole run at 900 rpm ends
  const fs::path whole = fresh_dir("from-reference");
  REQUIRE(run_job(bed_setup(fast), options(whole)).status == RunStatus::completed);
  check_same_state(read_checkpoint((dir / "out" / "checkpoint.h5").string()).state,
                   read_checkpoint((whole / "checkpoint.h5").string()).state);

  // a bed of other particles, or one already turning, is refused
  BedScene rough = fast;
  rough.sliding_friction = 0.5;
  RunOptions o = options(fresh_dir("from-refused"));
  o.start_from = (bed / "settled.h5").string();
  CHECK_THROWS_WITH(run_job(bed_setup(rough), o),
                    Contains("differs") && Contains("sliding_friction"));
  o.start_from = (whole / "checkpoint.h5").string();
  CHECK_THROWS_WITH(run_job(bed_setup(fast), o), Contains("after the bodies started moving"));
}

TEST_CASE("a checkpoint refuses lists that a removal has renumbered until the rebuild",
          "[checkpoint]") {
  test::TestEffects fx;
  fx.friction = true;
  const Scene scene = test::make_scene(fx, "[domain]\nmin = [0, 0, 0]\nmax = [0.05, 0.05, 0.05]\n");
  Simulation sim(scene, 1);
  for (int k = 0; k < 20; ++k)
    sim.add_particle(0, Vec3(0.01 + 0.0041 * (k % 5), 0.01 + 0.0041 * (k / 5), 0.01), Vec3::Zero());
  sim.refresh();
  State state = sim.state();
  const fs::path dir = fresh_dir("renumbered");
  // between steps the lists describe the particles: written
  CHECK_NOTHROW(write_checkpoint((dir / "ok.h5").string(), scene, state, JobCounters{}, 1, "periodic"));
  std::vector<char> remove(state.particles.size(), 0);
  remove[3] = 1;
  track_removed_particles(state, remove);
  state.particles.remove_flagged(remove);
  CHECK_THROWS_WITH(
      write_checkpoint((dir / "bad.h5").string(), scene, state, JobCounters{}, 1, "periodic"),
      Contains("between a removal or insertion and the neighbour rebuild"));
  CHECK_FALSE(fs::exists(dir / "bad.h5"));
}

namespace {

// a checkpoint of 20 frictional particles in contact rows, with pair lists
struct SmallCheckpoint {
  Scene scene;
  State state;
  std::string path;
};

SmallCheckpoint small_checkpoint(const std::string& name, const fs::path& dir) {
  test::TestEffects fx;
  fx.friction = true;
  SmallCheckpoint c{test::make_scene(fx, "[domain]\nmin = [0, 0, 0]\nmax = [0.05, 0.05, 0.05]\n"),
                    {}, (dir / name).string()};
  Simulation sim(c.scene, 1);
  for (int k = 0; k < 20; ++k)
    sim.add_particle(0, Vec3(0.0113 + 0.0041 * (k % 5), 0.0127 + 0.0041 * (k / 5), 0.0131),
                     Vec3::Zero());
  sim.refresh();
  c.state = sim.state();
  REQUIRE(c.state.pairs.partner.size() >= 8);
  write_checkpoint(c.path, c.scene, c.state, JobCounters{}, 1, "periodic");
  return c;
}

}  // namespace

TEST_CASE("a flipped byte in a checkpoint's values is refused naming the file and the dataset",
          "[checkpoint]") {
  const fs::path dir = fresh_dir("corrupt");
  {
    // a particle's x: its exponent byte, which sent one particle 757 m away
    const SmallCheckpoint c = small_checkpoint("position.h5", dir);
    REQUIRE_NOTHROW(read_checkpoint(c.path));
    const std::size_t at =
        test::find_first(c.path, test::bytes_of(c.state.particles.position.data(), 2));
    test::flip(c.path, at + 6, 0x10);
    CHECK_THROWS_WITH(read_checkpoint(c.path),
                      Contains(c.path) && Contains("/particles/position") &&
                          Contains("do not match their checksum") && Contains("corrupted"));
  }
  {
    // a partner in the pair list
    const SmallCheckpoint c = small_checkpoint("pairs.h5", dir);
    const std::size_t at =
        test::find_once(c.path, test::bytes_of(c.state.pairs.partner.data(), 8));
    test::flip(c.path, at, 0x80);
    CHECK_THROWS_WITH(read_checkpoint(c.path), Contains(c.path) &&
                                                   Contains("/contacts/pairs/partner") &&
                                                   Contains("do not match their checksum"));
  }
  {
    // the scene hash among the root attributes
    const SmallCheckpoint c = small_checkpoint("attributes.h5", dir);
    const std::string hash = scene_hash(c.scene);
    const std::size_t at = test::find_first(c.path, hash);
    test::flip(c.path, at + 3, 0x01);
    CHECK_THROWS_WITH(read_checkpoint(c.path),
                      Contains(c.path) && Contains("root attributes") && Contains("checksum"));
  }
}

TEST_CASE("a checkpoint whose header claims 2^31 particles is refused before allocating",
          "[checkpoint]") {
  const fs::path dir = fresh_dir("claims");
  const SmallCheckpoint c = small_checkpoint("claims.h5", dir);
  // the first [20, 3] dataspace in the file (dimensions and maximum
  // dimensions), a particle field's, made [2^31, 3]
  const std::string dims = test::u64_bytes(20) + test::u64_bytes(3);
  const std::string claimed = test::u64_bytes(std::uint64_t{1} << 31) + test::u64_bytes(3);
  test::patch(c.path, test::find_first(c.path, dims + dims), claimed + claimed);
  CHECK_THROWS_WITH(read_checkpoint(c.path), Contains(c.path) && Contains("/particles/") &&
                                                 Contains("2147483648"));
}

TEST_CASE("resuming from a damaged checkpoint is refused naming the file", "[checkpoint]") {
  const fs::path dir = fresh_dir("resume-damaged");
  RunOptions o = options(dir);
  o.stop_at_time = 0.005;
  REQUIRE(run_job(bed_setup({}), o).status == RunStatus::interrupted);
  o.stop_at_time = -1;
  o.resume = true;
  const std::string path = (dir / "checkpoint.h5").string();
  const Checkpoint good = read_checkpoint(path);
  REQUIRE(good.state.pairs.partner.size() >= 8);

  // the values checksummed: a flipped partner is found by its checksum
  fs::copy_file(path, path + ".good");
  test::flip(path, test::find_once(path, test::bytes_of(good.state.pairs.partner.data(), 8)), 0x40);
  CHECK_THROWS_WITH(run_job(bed_setup({}), o),
                    Contains(path) && Contains("/contacts/pairs/partner") && Contains("checksum"));

  // lists that name particles out of range, checksummed as written
  State bad = good.state;
  bad.pairs.partner[0] = static_cast<std::uint32_t>(bad.particles.size() + 7);
  write_checkpoint(path, bed_setup({}).scene, bad, good.job, good.threads, "final");
  CHECK_THROWS_WITH(run_job(bed_setup({}), o), Contains(path) && Contains("does not fit") &&
                                                   Contains("pair list names a particle"));

  // the good one still resumes
  fs::rename(path + ".good", path);
  o.stop_at_time = 0.006;
  CHECK(run_job(bed_setup({}), o).status == RunStatus::interrupted);
}

TEST_CASE("a checkpoint holding a non-finite value is refused naming the dataset and row",
          "[checkpoint]") {
  // written so, checksums and all (a version 1 file has none to catch an
  // edit): refused at the read, not left for the first step to find
  const fs::path dir = fresh_dir("non-finite");
  const SmallCheckpoint c = small_checkpoint("finite.h5", dir);
  REQUIRE(c.state.particles.size() > 3);
  State bad = c.state;
  bad.particles.velocity[3].y() = std::numeric_limits<double>::quiet_NaN();
  write_checkpoint(c.path, c.scene, bad, JobCounters{}, 1, "final");
  CHECK_THROWS_WITH(read_checkpoint(c.path),
                    Contains(c.path) && Contains("/particles/velocity row 3 is not finite") &&
                        Contains("nan"));
  bad = c.state;
  bad.particles.position[0].x() = std::numeric_limits<double>::infinity();
  write_checkpoint(c.path, c.scene, bad, JobCounters{}, 1, "final");
  CHECK_THROWS_WITH(read_checkpoint(c.path), Contains("/particles/position row 0 is not finite"));
  // the state as it was reads
  write_checkpoint(c.path, c.scene, c.state, JobCounters{}, 1, "final");
  CHECK(read_checkpoint(c.path).state.particles.velocity == c.state.particles.velocity);
}

TEST_CASE("a version 1 checkpoint without checksums is read with a warning", "[checkpoint]") {
  const fs::path dir = fresh_dir("version-1");
  const SmallCheckpoint c = small_checkpoint("old.h5", dir);
  {
    h5::Handle f = h5::open_file_rw(c.path);
    h5::write_attribute(f.id(), "version", "1");
    h5::close_file(f);
  }
  const Checkpoint read = read_checkpoint(c.path);
  CHECK_THAT(read.warning, Contains("format version 1") && Contains("cannot be verified"));
  CHECK(read.state.particles.position == c.state.particles.position);
  // and a version 2 one has none
  CHECK(read_checkpoint(small_checkpoint("new.h5", dir).path).warning.empty());
  {
    h5::Handle f = h5::open_file_rw(c.path);
    h5::write_attribute(f.id(), "version", "3");
    h5::close_file(f);
  }
  CHECK_THROWS_WITH(read_checkpoint(c.path),
                    Contains(c.path) && Contains("format version 3") && Contains("reads versions 1 and 2"));
}

TEST_CASE("a checkpoint that cannot be written leaves the last good one whole", "[checkpoint]") {
  const fs::path dir = fresh_dir("full-disk");
  {
    // the temporary file on /dev/full: ENOSPC at the first write
    const SmallCheckpoint c = small_checkpoint("checkpoint.h5", dir);
    test::link_to_dev_full(c.path + ".tmp");
    State later = c.state;
    later.time += 1;
    CHECK_THROWS_WITH(
        write_checkpoint(c.path, c.scene, later, JobCounters{}, 1, "periodic"),
        Contains(c.path + ": cannot write the checkpoint") && Contains("No space left on device"));
    CHECK_FALSE(fs::exists(fs::symlink_status(c.path + ".tmp")));
    check_same_state(read_checkpoint(c.path).state, c.state);
  }
  test::SmallDisk disk(dir / "disk", 256 * 1024);
  if (!disk.mounted()) {
    WARN("skipped the full tmpfs: " << disk.why());
    return;
  }
  {
    // a whole disk full: the write fails part way
    const SmallCheckpoint c = small_checkpoint("checkpoint.h5", disk.folder());
    disk.fill();
    State later = c.state;
    later.time += 1;
    CHECK_THROWS_WITH(
        write_checkpoint(c.path, c.scene, later, JobCounters{}, 1, "periodic"),
        Contains(c.path + ": cannot write the checkpoint") && Contains("No space left on device"));
    CHECK_FALSE(fs::exists(c.path + ".tmp"));
    check_same_state(read_checkpoint(c.path).state, c.state);
  }
}

TEST_CASE("a run on a full disk fails naming the file and ENOSPC", "[checkpoint]") {
  const fs::path dir = fresh_dir("run-full-disk");
  test::SmallDisk disk(dir / "disk", 256 * 1024);
  if (!disk.mounted()) {
    WARN("skipped: " << disk.why());
    return;
  }
  disk.fill(48 * 1024);
  const fs::path out = disk.folder() / "out";
  CHECK_THROWS_WITH(run_job(bed_setup({}), options(out)),
                    Contains(out.string()) && Contains("No space left on device"));
}
