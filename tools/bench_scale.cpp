// `screwdem bench scale`: how the cost of a particle-step grows with the bed.
// The turning feeder from settled beds of about 4000, 16 000, 50 000 and
// 100 000 particles (the larger two in the study's 150 x 150 mm bin), with
// the study's cohesion and without, on each thread count: particle-steps
// per second (median of the repeats), each stage's cost per particle-step,
// what the lists hold per particle and the heap each particle adds. Beds are
// made once (tools/scale_bed.h) and kept in --beds. `screwdem bench bed`
// makes the bed of any feeder scene, for `screwdem run --from`.
#include <malloc.h>
#include <toml++/toml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/gnuplot.h"
#include "dem/diagnostics.h"
#include "dem/neighbours.h"
#include "dem/simulation.h"
#include "tools/bench_stats.h"
#include "tools/commands.h"
#include "tools/scale_bed.h"

namespace screwdem::cli {
namespace {

struct ScaleBenchOptions {
  std::string scenes = "data/scenes";
  std::string beds = "build/bench-beds";
  std::vector<std::string> sizes{"4k", "16k", "50k", "100k"};
  std::vector<int> threads{1, 2};
  int steps = 300;
  int repeats = 3;
  double cohesion = 17.0;  // k |mg| of the cohesive case (the study's)
  std::string cases = "both";  // both, cohesive or dry (cohesion off)
  std::string plot;  // PNG ("": <beds>/scale.png)
  int bed_threads = 1;  // threads that relax a bed
};

// each size: the scene file in --scenes its bed is made from
const char* scene_of(const std::string& size) {
  if (size == "4k") return "feeder-reduced.toml";
  if (size == "16k") return "feeder-16k.toml";
  if (size == "50k") return "study-50k.toml";
  if (size == "100k") return "study-A.toml";
  throw CLI::ValidationError("--sizes", "'" + size + "' is none of 4k, 16k, 50k, 100k");
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the scene file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// the scene with the given cohesion (k |mg|; 0: the law off), no measurements
SceneSetup variant(const std::string& text, const std::string& file, double cohesion) {
  toml::table t = toml::parse(text, file);
  t.erase("measure");
  if (cohesion > 0) {
    t["contact"].as_table()->insert_or_assign("cohesion", cohesion);
  } else {
    t["effects"].as_table()->insert_or_assign("cohesion", false);
  }
  std::ostringstream s;
  s << t;
  return read_setup_text(s.str(), file);
}

std::size_t heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

struct Timing {
  double rate = 0;                 // particle-steps/s
  double stage_ns[kStages] = {};   // ns per particle-step
  double steps_per_rebuild = 0;
  double heap_bytes = 0;           // heap the run added, bytes
  double pair_entries = 0, pairs_within_reach = 0, pairs_touching = 0;
  double wall_entries = 0, walls_touching = 0;  // per particle
};

// what the lists hold per particle, at the run's end
void census(const Scene& scene, const State& s, Timing& t) {
  const Particles& p = s.particles;
  const auto n = static_cast<double>(p.size());
  std::size_t reach = 0;
  for (std::size_t i = 0; i + 1 < s.pairs.offset.size(); ++i)
    for (std::uint32_t k = s.pairs.offset[i]; k < s.pairs.offset[i + 1]; ++k) {
      const std::uint32_t j = s.pairs.partner[k];
      const double gap = (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j];
      if (gap < scene.max_cohesion_range) ++reach;
    }
  const ContactCensus c = contact_census(scene, s);
  t.pair_entries = static_cast<double>(s.pairs.partner.size()) / n;
  t.pairs_within_reach = static_cast<double>(reach) / n;
  t.pairs_touching = static_cast<double>(c.particle_contacts) / n;
  t.wall_entries = static_cast<double>(s.walls.part.size()) / n;
  t.walls_touching = static_cast<double>(c.wall_contacts) / n;
}

Timing time_once(const SceneSetup& setup, const State& bed, int threads, int steps) {
  const std::size_t heap0 = heap_in_use();
  State start = bed;
  if (!setup.scene.effects.tangential_friction) {
    start.pairs.history.clear();
    start.walls.history.clear();
  }
  Simulation sim(setup.scene, std::move(start), threads);
  for (int k = 0; k < 20; ++k) sim.step();  // lists and caches warm
  const StageTimes before = sim.stage_times();
  const std::uint64_t rebuilds0 = sim.state().rebuilds;
  std::uint64_t particle_steps = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    sim.step();
    particle_steps += sim.state().particles.size();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Timing t;
  t.rate = static_cast<double>(particle_steps) / wall;
  for (int s = 0; s < kStages; ++s)
    t.stage_ns[s] = 1e9 * (sim.stage_times()[s] - before[s]) / static_cast<double>(particle_steps);
  const std::uint64_t rebuilds = sim.state().rebuilds - rebuilds0;
  t.steps_per_rebuild = rebuilds ? static_cast<double>(steps) / static_cast<double>(rebuilds) : 0;
  t.heap_bytes = static_cast<double>(heap_in_use()) - static_cast<double>(heap0);
  census(setup.scene, sim.state(), t);
  return t;
}

struct Row {
  std::string size;
  std::size_t particles = 0;
  double cohesion = 0;
  int threads = 1;
  Timing median;  // the median rate's repeat, with the median rate
};

Row time_case(const std::string& size, const SceneSetup& setup, const State& bed, double cohesion,
              int threads, const ScaleBenchOptions& o) {
  std::vector<Timing> runs;
  std::vector<double> rates;
  for (int r = 0; r < o.repeats; ++r) {
    runs.push_back(time_once(setup, bed, threads, o.steps));
    rates.push_back(runs.back().rate);
  }
  const double m = median(rates);
  Row row{size, bed.particles.size(), cohesion, threads, runs.front()};
  for (const Timing& t : runs)
    if (t.rate == m) row.median = t;
  // the heap is the first run's: later runs reuse what the allocator kept
  row.median.heap_bytes = runs.front().heap_bytes;
  return row;
}

void print_table(const std::vector<Row>& rows) {
  std::printf(
      "\n| bed | particles | cohesion (\\|mg\\|) | threads | M p-steps/s | ns/p-step | integrate | neighbours "
      "| forces | steps/rebuild | pair entries/p | within reach/p | touching/p | wall entries/p "
      "| wall touching/p | heap kB/p |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Row& r : rows) {
    const Timing& t = r.median;
    const double ns = 1e9 / t.rate;
    const auto stage = [&](Stage s) { return t.stage_ns[static_cast<int>(s)]; };
    std::printf(
        "| %s | %zu | %s | %d | %.2f | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f | %.2f | %.2f | "
        "%.2f | %.2f | %.2f |\n",
        r.size.c_str(), r.particles, r.cohesion > 0 ? std::to_string(static_cast<int>(r.cohesion)).c_str() : "off",
        r.threads, t.rate / 1e6, ns, stage(Stage::integrate), stage(Stage::neighbours),
        stage(Stage::forces), t.steps_per_rebuild, t.pair_entries, t.pairs_within_reach,
        t.pairs_touching, t.wall_entries, t.walls_touching,
        t.heap_bytes / static_cast<double>(r.particles) / 1e3);
  }
}

void plot(const std::vector<Row>& rows, const std::vector<int>& threads, const std::string& png) {
  std::ostringstream data, gp;
  gp << "set terminal pngcairo size 900,560 noenhanced font 'Sans,11'\n"
     << "set output " << gnuplot_quoted(png) << "\n"
     << "set title 'screwdem bench scale: the turning feeder, cost per particle-step'\n"
     << "set xlabel 'particles'\nset ylabel 'ns per particle-step (wall time x threads)'\n"
     << "set logscale x\nset grid\nset yrange [0:*]\nset key top left\nplot ";
  int block = 0;
  for (const bool cohesive : {true, false})
    for (const int th : threads) {
      bool any = false;
      for (const Row& r : rows)
        if ((r.cohesion > 0) == cohesive && r.threads == th) {
          data << r.particles << " " << 1e9 * th / r.median.rate << "\n";
          any = true;
        }
      if (!any) continue;
      data << "\n\n";
      gp << (block ? ", " : "") << "$DATA index " << block << " using 1:2 with linespoints lw 2 title "
         << gnuplot_quoted((cohesive ? "cohesion, " : "no cohesion, ") + std::to_string(th) +
                           (th == 1 ? " thread" : " threads"));
      ++block;
    }
  gp << "\n";
  if (block) run_gnuplot(gp.str(), data.str(), png, "the scaling plot");
}

void run_scale_bench(const ScaleBenchOptions& o) {
  std::vector<Row> rows;
  for (const std::string& size : o.sizes) {
    const std::string file = (std::filesystem::path(o.scenes) / scene_of(size)).string();
    const std::string text = read_text(file);
    const SceneSetup cohesive = variant(text, file, o.cohesion);
    const State bed =
        cached_lattice_bed(cohesive, (std::filesystem::path(o.beds) / (size + ".h5")).string(),
                           o.bed_threads);
    std::printf("%s: %s, %zu particles\n", size.c_str(), file.c_str(), bed.particles.size());
    std::fflush(stdout);
    std::vector<double> cases;
    if (o.cases != "dry") cases.push_back(o.cohesion);
    if (o.cases != "cohesive") cases.push_back(0);
    for (const double k : cases) {
      const SceneSetup setup = k > 0 ? cohesive : variant(text, file, 0);
      for (const int th : o.threads) rows.push_back(time_case(size, setup, bed, k, th, o));
    }
  }
  std::printf(
      "\nscrewdem bench scale: the turning feeder from lattice beds relaxed with the screw still "
      "(%s); %d steps a timing after 20 warm-up steps, no measurements, median of %d\n",
      o.beds.c_str(), o.steps, o.repeats);
  print_table(rows);
  std::printf(
      "\n(ns/p-step: wall time per particle-step, the stage columns from the stage clocks; the "
      "force stage's gather, laws, scatter and walls apart: tools/bench/scale_profile.sh. Lists at "
      "the last step: entries per particle; within reach: gap below the cohesion range; "
      "touching: overlap. heap kB/p: heap the run adds (state copy, lists, scratch) per "
      "particle, the first repeat)\n");
  const std::string png =
      o.plot.empty() ? (std::filesystem::path(o.beds) / "scale.png").string() : o.plot;
  plot(rows, o.threads, png);
  std::printf("plot: %s\n", png.c_str());
}

}  // namespace

void add_bench_scale_command(CLI::App& bench) {
  auto o = std::make_shared<ScaleBenchOptions>();
  auto* cmd = bench.add_subcommand(
      "scale", "The turning feeder from beds of 4000 to 100 000 particles: cost per particle-step");
  cmd->add_option("--scenes", o->scenes, "Folder of the scene files (feeder-reduced.toml, "
                                         "feeder-16k.toml, study-50k.toml, study-A.toml)")
      ->capture_default_str();
  cmd->add_option("--beds", o->beds, "Folder the settled beds are kept in (made when absent)")
      ->capture_default_str();
  cmd->add_option("--sizes", o->sizes, "Beds: 4k, 16k, 50k, 100k")->capture_default_str();
  cmd->add_option("--threads", o->threads, "Thread counts")
      ->check(kTimedThreads)->capture_default_str();
  cmd->add_option("--steps", o->steps, "Steps a timing")->check(kStepCount)->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Timings a case (the median is printed)")
      ->check(kRepeatCount)->capture_default_str();
  cmd->add_option("--cohesion", o->cohesion, "k (|mg|) of the cohesive case and of the beds")
      ->check(finite_range(1e-6, 1e6))
      ->capture_default_str();
  cmd->add_option("--cases", o->cases, "both, cohesive (the --cohesion case) or dry (cohesion off)")
      ->check(CLI::IsMember({"both", "cohesive", "dry"}))
      ->capture_default_str();
  cmd->add_option("--bed-threads", o->bed_threads, "Threads that relax a bed that is made")
      ->check(kTimedThreads)->capture_default_str();
  cmd->add_option("--plot", o->plot, "PNG of ns per particle-step against N (default BEDS/scale.png)");
  cmd->callback([o]() { run_scale_bench(*o); });

  auto scene = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* bed = bench.add_subcommand(
      "bed", "Make a feeder scene's settled bed cheaply: a lattice relaxed with the screw still");
  bed->add_option("scene", *scene, "Feeder scene file")->required();
  bed->add_option("--out", *out, "settled.h5 to write (for screwdem run --from)")->required();
  bed->callback([scene, out]() {
    const SceneSetup setup = read_setup_file(*scene);
    std::filesystem::remove(*out);
    cached_lattice_bed(setup, *out, 0);
  });
}

}  // namespace screwdem::cli
