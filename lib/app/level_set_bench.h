// Benchmark of wall queries (not a test): nanoseconds per signed-distance
// query (value + gradient) for particles streaming past a meshed cylinder and
// past the blade of a real screw, with the build time and memory of the level
// sets at several voxel sizes.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/vec3.h"
#include "core/triangle_mesh.h"

namespace screwdem {

/// What bench_sdf measures. The body is a closed cylinder about x (the
/// screw's outer envelope in the study); query points lie in the shell where
/// particle centres touch it (surface distance 0.2 to 2.5 mm).
struct SdfBenchOptions {
  std::vector<double> voxel_sizes{4e-4, 2e-4, 1e-4};  ///< world units (m)
  std::vector<int> threads{1, 2};                     ///< OpenMP thread counts
  double radius = 0.019;                              ///< m
  double length = 0.3;                                ///< m
  int segments = 1024;                                ///< sides of the meshed prism
  double exterior_band = 2.7e-3;  ///< m: 2 mm radius + 0.4 mm skin + 0.1 mm overlap + 2 voxels
  double interior_band = 0.5e-3;  ///< m, at least two voxels
  std::size_t queries = 2000000;  ///< points per pattern
  int repeats = 5;                ///< timings per cell; the median is reported
  std::string cache_dir;          ///< where to keep the grids; empty: always build (a cached grid
                                  ///< shows its read time, marked "r", in the build column)
};

/// One timing: a voxel size (0 for the analytic cylinder), an access pattern
/// and a thread count.
struct SdfBenchResult {
  double voxel_size = 0;  ///< m, 0 = analytic SolidCylinder
  std::string pattern;    ///< cylinder: "path", "loop", "bed20k", "bed2k", "sorted" or "random";
                          ///< screw: "contact20k", "contact2k", "feeder20k" or "random"
  int threads = 1;
  double ns_per_query = 0;  ///< median wall time / queries, ns (all threads together)
  double cpu_ns_per_query =
      0;                     ///< median CPU time of all threads / queries, ns (one thread's cost)
  double build_seconds = 0;  ///< conversion time, s (0 when read from the cache)
  double read_seconds = 0;   ///< time to read the grid from the cache, s (0 when built)
  std::uint64_t memory_bytes = 0;
  std::uint64_t active_voxels = 0;
};

/// Runs the benchmark, prints a table to `out` as it goes and returns the
/// rows. Patterns, all in the shell 0.2 to 2.5 mm off the side:
///  - "path": one helix round the cylinder in 0.05 mm steps, never back
///    (a stream through memory not touched before: the cold case);
///  - "loop": the first 2,000 points (0.1 m) of that path again and again:
///    everything in cache, the cost of the arithmetic alone;
///  - "bed20k", "bed2k": 20,000 or 2,000 particles sorted by 2 mm cells, all
///    queried each step, the bed turning 5 um per step (what a DEM step
///    does: the same neighbourhoods step after step);
///  - "sorted": `queries` uniform points ordered by 2 mm cells (dense);
///  - "random": the same points shuffled (no coherence at all).
/// Wall time on a shared machine counts other programs' time too: the CPU
/// time column is the steadier measure of a query's cost.
std::vector<SdfBenchResult> bench_sdf(const SdfBenchOptions& options, std::ostream& out);

/// What bench_sdf_screw measures: the blade of a screw (generate_blade_mesh,
/// body frame) as a level set with the bands a feeder scene gives it, queried
/// by beds of particles that the turning screw conveys.
struct SdfScrewBenchOptions {
  TriangleMesh blade;  ///< m, closed
  std::string name;    ///< for the table, e.g. "blade of A"
  Vec3 axis_origin = Vec3::Zero();
  Vec3 axis_direction = Vec3::UnitX();  ///< unit
  double shaft_radius = 0.006;          ///< m
  double casing_radius = 0.020;         ///< m: the feeder's tube
  /// m per turn: how far the blade advances along +axis per turn of the body
  /// angle (hand * pitch); the conveying motion follows this helix.
  double lead = 0.036;
  double particle_radius = 2e-3;  ///< m
  double reach = 2.44e-3;         ///< m: radius + skin + cohesion range; bands as a feeder scene
  double rpm = 600;               ///< turning speed
  double dt = 1.1e-5;             ///< s per step (the reduced feeder's)
  std::vector<double> voxel_sizes{2e-4, 1e-4};  ///< m
  std::vector<int> threads{1, 2};
  std::size_t queries = 2000000;  ///< queries per timing
  int repeats = 5;                ///< timings per cell; the median is reported
  std::string cache_dir;          ///< empty: always build
};

/// Runs the screw benchmark, prints a table to `out` and returns the rows.
/// Every pattern is a bed of particle centres sorted by 2 mm cells (as the
/// DEM sorts them), all queried each step, moved each step by the conveying
/// motion in the body frame (turned back by omega dt about the axis and
/// carried along the blade's helix, so each keeps its place on the blade):
///  - "contact20k", "contact2k": 20,000 or 2,000 centres touching the blade
///    (exact distance radius - 0.1 mm to the reach): every query in the band;
///  - "feeder20k": 20,000 centres anywhere in the channel between shaft and
///    casing (what a feeder step asks: most are far from the blade surface);
///  - "random": the contact20k queries shuffled (no coherence at all).
std::vector<SdfBenchResult> bench_sdf_screw(const SdfScrewBenchOptions& options, std::ostream& out);

}  // namespace screwdem
