// `screwdem bench core`: particle-steps per second of the DEM core on a
// dense settled bed, with all effects on and with each one off in turn.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/random.h"
#include "dem/diagnostics.h"
#include "dem/simulation.h"
#include "dem/sources.h"
#include "io/scene_file.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

struct CoreBenchOptions {
  int particles = 20000;
  int steps = 1000;
  int repeats = 5;
  double cohesion = 5.0;    // k |mg| when cohesion is on
  bool all_only = false;    // time only the case with every effect on
  bool one_thread = false;  // time only one thread
};

// a box bin holding a jittered cubic lattice of 4 mm particles, columns of
// `side` x `side`; gravity compresses it into a dense bed
std::string bed_scene(const Effects& fx, int side, int layers, double cohesion) {
  auto b = [](bool v) { return v ? "true" : "false"; };
  const double d = 0.004, w = side * d + 0.001, h = layers * d + 0.01;
  char buf[4096];
  std::snprintf(buf, sizeof buf,
                "[scene]\nname = \"bench-bed\"\n"
                "[effects]\ngravity = %s\ndamping = %s\ntangential_friction = %s\n"
                "rolling_friction = %s\ncohesion = %s\n"
                "[[materials]]\nname = \"powder\"\n"
                "[[particle_types]]\nname = \"p\"\nmaterial = \"powder\"\ndiameter = 0.004\n"
                "[contact]\ncohesion = %g\n"
                "[[walls]]\nname = \"bin\"\nmaterial = \"powder\"\nshape = \"box\"\n"
                "min = [0, 0, 0]\nmax = [%g, %g, %g]\n"
                "[settle]\nenabled = false\n",
                b(fx.gravity), b(fx.damping), b(fx.tangential_friction), b(fx.rolling_friction),
                b(fx.cohesion), cohesion, w, w, h);
  return buf;
}

State make_bed(const CoreBenchOptions& o, int& side, int& layers) {
  side = static_cast<int>(std::ceil(std::sqrt(o.particles / 20.0)));
  layers = (o.particles + side * side - 1) / (side * side);
  Effects all;
  const Scene scene = read_scene_text(bed_scene(all, side, layers, o.cohesion), "<bench>");
  Simulation sim(scene, 0);
  Random rng(7);
  const double d = 0.004;
  for (int k = 0; k < o.particles; ++k) {
    const int ix = k % side, iy = (k / side) % side, iz = k / (side * side);
    const Vec3 jitter(rng.uniform(-1, 1), rng.uniform(-1, 1), 0);
    sim.add_particle(
        0, Vec3(0.0005 + d * (ix + 0.5), 0.0005 + d * (iy + 0.5), d * (iz + 0.5)) + 2e-5 * jitter,
        Vec3::Zero());
  }
  sim.refresh();
  // let gravity compress the lattice into a bed with its contacts formed
  sim.run_until(0.02);
  const ContactCensus c = contact_census(scene, sim.state());
  const double n = static_cast<double>(sim.state().particles.size());
  std::printf("bed: %.2f list entries, %.2f particle contacts and %.2f wall contacts per particle\n",
              sim.state().pairs.partner.size() / n, c.particle_contacts / n, c.wall_contacts / n);
  return sim.state();
}

double rate(const std::string& text, const State& bed, int threads, int steps) {
  const Scene scene = read_scene_text(text, "<bench>");
  Simulation sim(scene, threads);
  sim.state() = bed;
  sim.refresh();
  for (int k = 0; k < 50; ++k) sim.step();  // warm caches and lists
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) sim.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return static_cast<double>(bed.particles.size()) * steps / wall;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void run_core_bench(const CoreBenchOptions& o) {
  int side = 0, layers = 0;
  const State bed = make_bed(o, side, layers);
  std::printf(
      "screwdem bench core: %zu particles (4 mm, study material) in a %d x %d column "
      "bin, %d layers, compressed by gravity for 0.02 s; %d steps per timing, median of %d\n\n",
      bed.particles.size(), side, side, layers, o.steps, o.repeats);
  struct Case {
    const char* name;
    Effects fx;
  };
  std::vector<Case> cases;
  cases.push_back({"all effects", Effects{}});
  auto off = [](const char* n, bool Effects::*flag) {
    Effects e;
    e.*flag = false;
    return Case{n, e};
  };
  if (!o.all_only) {
    cases.push_back(off("no gravity", &Effects::gravity));
    cases.push_back(off("no damping", &Effects::damping));
    cases.push_back(off("no tangential friction", &Effects::tangential_friction));
    cases.push_back(off("no rolling friction", &Effects::rolling_friction));
    cases.push_back(off("no cohesion", &Effects::cohesion));
  }
  std::printf("%-24s %16s %16s %8s\n", "case", "1 thread (M/s)", "2 threads (M/s)", "speedup");
  for (const Case& c : cases) {
    const std::string text = bed_scene(c.fx, side, layers, o.cohesion);
    std::vector<double> one, two;
    for (int r = 0; r < o.repeats; ++r) {
      one.push_back(rate(text, bed, 1, o.steps));
      two.push_back(o.one_thread ? 0.0 : rate(text, bed, 2, o.steps));
    }
    const double m1 = median(one), m2 = median(two);
    std::printf("%-24s %16.2f %16.2f %8.2f\n", c.name, m1 / 1e6, m2 / 1e6, m2 / m1);
    std::fflush(stdout);
  }
  std::printf("\n(particle-steps per second, in millions; median of %d)\n", o.repeats);
}

}  // namespace

void add_bench_core_command(CLI::App& bench) {
  auto o = std::make_shared<CoreBenchOptions>();
  auto* cmd = bench.add_subcommand(
      "core", "DEM core: particle-steps/s on a dense bed, each effect off in turn");
  cmd->add_option("--particles", o->particles, "Particles in the bed")->capture_default_str();
  cmd->add_option("--steps", o->steps, "Steps per timing")->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Timings per case (the median is printed)")
      ->capture_default_str();
  cmd->add_flag("--all-only", o->all_only, "Only the case with every effect on");
  cmd->add_flag("--one-thread", o->one_thread, "Only one thread (for profilers)");
  cmd->callback([o]() { run_core_bench(*o); });
}

}  // namespace screwdem::cli
