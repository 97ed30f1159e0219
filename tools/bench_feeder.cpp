// `screwdem bench feeder`: particle-steps per second of a feeder with its
// screw turning, from one settled bed, with every effect and measurement on
// and with each one off in turn. What a scene leaves out should cost
// nothing: an effect or a measurement that is off must not cost more than
// the noise between repeats.
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "feeder/measurements.h"
#include "core/error.h"
#include "dem/diagnostics.h"
#include "dem/simulation.h"
#include "io/checkpoint.h"
#include "io/force_network_files.h"
#include "app/run_job.h"
#include "io/scene_file.h"
#include "tools/bench_stats.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

struct FeederBenchOptions {
  std::string scene;  // "" : the built-in scene
  std::string bed;    // settled.h5 of that scene ("" : settle here)
  int steps = 1500;
  int repeats = 3;
  std::vector<int> threads{1, 2};
  bool all_only = false;
  std::string out_dir = "/tmp";  // force-network files of the timed runs go here
};

// one timed variant of the scene
struct Variant {
  std::string name;
  std::string text;
};

std::string serialise(const toml::table& t) {
  std::ostringstream s;
  s << t;
  return s.str();
}

std::vector<Variant> variants(const std::string& base_text, const std::string& file,
                              bool all_only) {
  const toml::table base = toml::parse(base_text, file);
  std::vector<Variant> v{{"everything on", serialise(base)}};
  if (all_only) return v;
  for (const char* effect :
       {"gravity", "damping", "tangential_friction", "rolling_friction", "cohesion"}) {
    const toml::table* fx = base["effects"].as_table();
    if (!fx || !fx->get(effect) || !fx->get(effect)->value_or(false)) continue;
    toml::table t = base;
    t["effects"].as_table()->insert_or_assign(effect, false);
    v.push_back({std::string("no ") + effect, serialise(t)});
  }
  if (const toml::table* m = base["measure"].as_table()) {
    for (const char* key :
         {"drive_torque", "blade_tips", "box", "velocity_field", "force_network"}) {
      if (!m->get(key)) continue;
      toml::table t = base;
      t["measure"].as_table()->erase(key);
      v.push_back({std::string("no measure.") + key, serialise(t)});
    }
    toml::table t = base;
    t.erase("measure");
    v.push_back({"no measurements", serialise(t)});
  }
  return v;
}

// the bed: read from a settled checkpoint, or filled and settled here
State settled_bed(const SceneSetup& setup, const std::string& bed_file) {
  if (!bed_file.empty()) {
    Checkpoint c = read_checkpoint(bed_file);
    adopt_bed(c, setup.scene, bed_file);
    return c.state;
  }
  std::printf(
      "settling the bed (give --bed settled.h5, from [output] checkpoint_at_settle, to skip)\n");
  std::fflush(stdout);
  Simulation sim(setup.scene);
  while (sim.state().phase == Phase::fill || sim.state().phase == Phase::settle) sim.step();
  return sim.state();
}

// steps with the series and measurements sampled as a run samples them
double rate(const SceneSetup& setup, const State& bed, int threads, const FeederBenchOptions& o) {
  State start = bed;
  if (!setup.scene.effects.tangential_friction) {
    // without friction a state keeps no tangential history
    start.pairs.history.clear();
    start.walls.history.clear();
  }
  Simulation sim(setup.scene, std::move(start), threads);
  Measurements measure(setup.scene, setup.measure, screw_context(setup.feeder));
  std::unique_ptr<ForceNetworkFiles> network;
  if (setup.measure.force_network.enabled) network = std::make_unique<ForceNetworkFiles>(o.out_dir);
  const double interval = setup.scene.output.series_interval;
  const auto every =
      static_cast<std::uint64_t>(std::max(1.0, std::round(interval / setup.scene.dt)));
  std::vector<double> row;
  std::uint64_t particle_steps = 0;
  for (int k = 0; k < 50; ++k) sim.step();  // warm caches and lists
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < o.steps; ++k) {
    sim.step();
    particle_steps += sim.state().particles.size();
    if (sim.state().step % every == 0) {
      const ContactCensus c = contact_census(setup.scene, sim.state());  // the run's base series
      row.assign(1, c.energies.translational);
      measure.sample(sim.state(), row);
      if (const std::optional<ForceNetwork> n = measure.after_sample(sim.state())) network->write(*n);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return static_cast<double>(particle_steps) / wall;
}

void run_feeder_bench(const FeederBenchOptions& o) {
  const std::string file = o.scene.empty() ? "<built-in default scene>" : o.scene;
  std::string text;
  if (o.scene.empty()) {
    text = std::string(builtin_scene_text());
  } else {
    std::ifstream in(o.scene, std::ios::binary);
    if (!in) throw Error(o.scene + ": cannot open the scene file");
    std::ostringstream buf;
    buf << in.rdbuf();
    text = buf.str();
  }
  const SceneSetup base = read_setup_text(text, file);
  const State bed = settled_bed(base, o.bed);
  std::printf(
      "screwdem bench feeder: scene '%s' (%s), %zu particles, screw turning; %d steps per "
      "timing after 50 warm-up steps, series and measurements sampled as a run samples them, "
      "median of %d (cases alternate)\n\n",
      base.scene.name.c_str(), file.c_str(), bed.particles.size(), o.steps, o.repeats);
  std::vector<Variant> cases = variants(text, file, o.all_only);
  std::vector<SceneSetup> setups;
  for (const Variant& v : cases)
    setups.push_back(read_setup_text(v.text, file + " (" + v.name + ")"));

  // alternate the cases inside each repeat so that machine noise spreads over all
  std::vector<std::vector<std::vector<double>>> rates(
      cases.size(), std::vector<std::vector<double>>(o.threads.size()));
  for (int r = 0; r < o.repeats; ++r)
    for (std::size_t c = 0; c < cases.size(); ++c)
      for (std::size_t t = 0; t < o.threads.size(); ++t)
        rates[c][t].push_back(rate(setups[c], bed, o.threads[t], o));

  std::printf("%-28s", "case");
  for (int t : o.threads) std::printf(" %10d thr", t);
  std::printf(" %12s %10s\n", "vs all on", "spread");
  const double reference = median(rates[0][0]);
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::printf("%-28s", cases[c].name.c_str());
    for (std::size_t t = 0; t < o.threads.size(); ++t)
      std::printf(" %14.2f", median(rates[c][t]) / 1e6);
    const auto [lo, hi] = std::minmax_element(rates[c][0].begin(), rates[c][0].end());
    std::printf(" %11.3fx %9.1f%%\n", median(rates[c][0]) / reference,
                100.0 * (*hi - *lo) / median(rates[c][0]));
  }
  std::printf(
      "\n(particle-steps per second, in millions, median; 'vs all on' and 'spread' (max - min "
      "over repeats, of the median) for %d thread(s))\n",
      o.threads.front());
}

}  // namespace

void add_bench_feeder_command(CLI::App& bench) {
  auto o = std::make_shared<FeederBenchOptions>();
  auto* cmd = bench.add_subcommand(
      "feeder",
      "A feeder with its screw turning: particle-steps/s, each effect and measurement off in turn");
  cmd->add_option("scene", o->scene, "Scene file (default: the built-in reduced feeder)");
  cmd->add_option(
      "--bed", o->bed,
      "settled.h5 of that scene ([output] checkpoint_at_settle); default: settle first");
  cmd->add_option("--steps", o->steps, "Steps per timing")
      ->check(kStepCount)->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Timings per case (the median is printed)")
      ->check(kRepeatCount)->capture_default_str();
  cmd->add_option("--threads", o->threads, "Thread counts")
      ->check(kTimedThreads)->capture_default_str();
  cmd->add_flag("--all-only", o->all_only, "Only the case with everything on");
  cmd->callback([o]() { run_feeder_bench(*o); });
}

}  // namespace screwdem::cli
