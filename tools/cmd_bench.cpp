// `screwdem bench ...`: benchmarks (not tests): they print rates, never judge.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "app/level_set_bench.h"
#include "io/builtin_designs.h"
#include "io/wall_shapes.h"
#include "screws/blade_mesh.h"
#include "screws/blade_profile.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

struct SdfBenchCommand {
  std::vector<double> cylinder_voxels_mm{0.4, 0.2, 0.1};
  std::vector<double> screw_voxels_mm{0.2, 0.1};
  std::vector<int> threads{1, 2};
  std::size_t queries = 2000000;
  int repeats = 5;
  std::string screw = "A";
  int facets_per_turn = 128;
  bool no_cylinder = false, no_screw = false, cache = false;
};

std::vector<double> metres(const std::vector<double>& mm, const char* option) {
  std::vector<double> m;
  for (double v : mm) {
    if (!(v > 0) || !std::isfinite(v))
      throw Error(std::string(option) + ": voxel sizes must be positive (mm)");
    m.push_back(v * 1e-3);
  }
  return m;
}

void run_sdf_bench(const SdfBenchCommand& c) {
  const std::string cache = c.cache ? level_set_cache_dir() : std::string();
  if (!c.no_cylinder) {
    SdfBenchOptions o;
    o.voxel_sizes = metres(c.cylinder_voxels_mm, "--cylinder-voxels");
    o.threads = c.threads;
    o.queries = c.queries;
    o.repeats = c.repeats;
    o.cache_dir = cache;
    bench_sdf(o, std::cout);
    std::cout << "\n";
  }
  if (!c.no_screw) {
    // the blade as a feeder scene builds it, beside an exact shaft
    const ScrewDesign d = design_by_name_or_file(c.screw);
    MeshResolution res;
    res.facets_per_turn = c.facets_per_turn;
    SdfScrewBenchOptions o;
    o.blade = generate_blade_mesh(d, res).mesh;
    o.name = "blade of " + d.name;
    o.axis_origin = d.origin;
    o.axis_direction = d.axis;
    o.shaft_radius = d.shaft_radius();
    o.lead = d.hand() * pitch_at(d, d.start + 0.5 * d.length);
    o.voxel_sizes = metres(c.screw_voxels_mm, "--screw-voxels");
    o.threads = c.threads;
    o.queries = c.queries;
    o.repeats = c.repeats;
    o.cache_dir = cache;
    bench_sdf_screw(o, std::cout);
  }
  std::cout << "(ns per query, value + gradient: wall time of all threads / queries, and CPU "
               "time of all threads / queries)\n";
}

}  // namespace

void add_bench_sdf_command(CLI::App& bench) {
  auto c = std::make_shared<SdfBenchCommand>();
  auto* cmd = bench.add_subcommand(
      "sdf", "Wall queries: ns per signed-distance query past a cylinder and a screw's blade");
  cmd->add_option("--cylinder-voxels", c->cylinder_voxels_mm, "Voxel sizes of the cylinder, mm")
      ->capture_default_str();
  cmd->add_option("--screw-voxels", c->screw_voxels_mm, "Voxel sizes of the screw blade, mm")
      ->capture_default_str();
  cmd->add_option("--threads", c->threads, "Thread counts")
      ->check(kTimedThreads)->capture_default_str();
  cmd->add_option("--queries", c->queries, "Queries per timing")
      ->check(kStepCount)->capture_default_str();
  cmd->add_option("--repeats", c->repeats, "Timings per cell (the median is printed)")
      ->check(kRepeatCount)->capture_default_str();
  cmd->add_option("--screw", c->screw, "Design: a built-in name (A, B, C, D) or a design file")
      ->capture_default_str();
  cmd->add_option("--facets-per-turn", c->facets_per_turn, "Blade mesh resolution")
      ->capture_default_str();
  cmd->add_flag("--no-cylinder", c->no_cylinder, "Skip the cylinder");
  cmd->add_flag("--no-screw", c->no_screw, "Skip the screw");
  cmd->add_flag("--cache", c->cache,
                "Keep the grids in the level-set cache ($SCREWDEM_CACHE, ...) and read them from "
                "there (the build column then shows the read time, marked r)");
  cmd->callback([c]() { run_sdf_bench(*c); });
}

void add_bench_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "Benchmarks: particle-steps per second, ns per query");
  cmd->require_subcommand(1);
  add_bench_core_command(*cmd);
  add_bench_feeder_command(*cmd);
  add_bench_scale_command(*cmd);
  add_bench_sdf_command(*cmd);
  add_bench_threads_command(*cmd);
}

}  // namespace screwdem::cli
