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
#include "tools/bench_stats.h"
#include "tools/commands.h"
#include "tools/lattice_bed.h"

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

State make_bed(const CoreBenchOptions& o, int& side, int& layers) {
  LatticeBed lattice;
  lattice.particles = o.particles;
  lattice.cohesion = o.cohesion;
  side = lattice.side();
  layers = lattice.layers();
  const Scene scene = read_scene_text(lattice.scene_text(), "<bench>");
  Simulation sim(scene, 0);
  lattice.place(sim);
  sim.refresh();
  // let gravity compress the lattice into a bed with its contacts formed
  sim.run_until(0.02);
  const ContactCensus c = contact_census(scene, sim.state());
  const double n = static_cast<double>(sim.state().particles.size());
  std::printf(
      "bed: %.2f list entries, %.2f particle contacts and %.2f wall contacts per particle\n",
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
    LatticeBed lattice;
    lattice.particles = o.particles;
    lattice.cohesion = o.cohesion;
    lattice.effects = c.fx;
    const std::string text = lattice.scene_text();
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
  cmd->add_option("--particles", o->particles, "Particles in the bed")
      ->check(kParticleCount)->capture_default_str();
  cmd->add_option("--steps", o->steps, "Steps per timing")
      ->check(kStepCount)->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Timings per case (the median is printed)")
      ->check(kRepeatCount)->capture_default_str();
  cmd->add_flag("--all-only", o->all_only, "Only the case with every effect on");
  cmd->add_flag("--one-thread", o->one_thread, "Only one thread (for profilers)");
  cmd->callback([o]() { run_core_bench(*o); });
}

}  // namespace screwdem::cli
