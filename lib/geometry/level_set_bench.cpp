#include "geometry/level_set_bench.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <ostream>
#include <random>

#include "geometry/analytic_shapes.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"

namespace screwdem {
namespace {

constexpr double kNearest = 0.2e-3, kFarthest = 2.5e-3;  // m, surface distances of the points

// a closed cylinder about x from 0 to `length`, vertices on the circle
TriangleMesh cylinder(double radius, double length, int segments) {
  TriangleMesh m;
  const auto n = static_cast<std::uint32_t>(segments);
  for (int end = 0; end < 2; ++end) {
    for (std::uint32_t s = 0; s < n; ++s) {
      const double a = 2 * M_PI * s / n;
      m.vertices.emplace_back(end ? length : 0.0, radius * std::cos(a), radius * std::sin(a));
    }
  }
  m.vertices.emplace_back(0.0, 0.0, 0.0);
  m.vertices.emplace_back(length, 0.0, 0.0);
  for (std::uint32_t s = 0; s < n; ++s) {
    const std::uint32_t t = (s + 1) % n;
    m.triangles.push_back({s, t, n + t});
    m.triangles.push_back({s, n + t, n + s});
    m.triangles.push_back({2 * n, t, s});
    m.triangles.push_back({2 * n + 1, n + s, n + t});
  }
  return m;
}

// a helix round the axis in 0.05 mm steps, 4 mm pitch, distance drifting in and out
std::vector<Vec3> path_points(const SdfBenchOptions& o) {
  std::vector<Vec3> p(o.queries);
  const double step = 0.05e-3, pitch = 4e-3;
  double angle = 0, x = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double s = double(k) * step;
    const double d = kNearest + (kFarthest - kNearest) * 0.5 * (1 + std::sin(s / 3e-3));
    const double r = o.radius + d;
    angle += step / r;
    x = std::fmod(x + step * pitch / (2 * M_PI * r), o.length);
    p[k] = Vec3(x, r * std::cos(angle), r * std::sin(angle));
  }
  return p;
}

// 3 x 21 bits interleaved: z-order of cells
std::uint64_t morton(std::uint64_t i, std::uint64_t j, std::uint64_t k) {
  auto spread = [](std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
  };
  return spread(i) | spread(j) << 1 | spread(k) << 2;
}

// `n` points uniform in the shell, ordered by 2 mm cells (z-order)
std::vector<Vec3> sorted_points(const SdfBenchOptions& o, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::pair<std::uint64_t, Vec3>> keyed(n);
  const double cell = 2e-3, offset = o.radius + kFarthest;
  const double r0 = o.radius + kNearest, r1 = o.radius + kFarthest;
  for (auto& [key, p] : keyed) {
    // uniform in volume: radius squared uniform
    const double x = o.length * unit(rng), a = 2 * M_PI * unit(rng);
    const double r = std::sqrt(r0 * r0 + (r1 * r1 - r0 * r0) * unit(rng));
    p = Vec3(x, r * std::cos(a), r * std::sin(a));
    key = morton(std::uint64_t(x / cell), std::uint64_t((p.y() + offset) / cell),
                 std::uint64_t((p.z() + offset) / cell));
  }
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vec3> p(keyed.size());
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = keyed[k].second;
  return p;
}

// a sorted bed of particles, all queried each step, turning 5 um per step about the axis
std::vector<Vec3> bed_points(const SdfBenchOptions& o, std::size_t bed_size) {
  const std::size_t particles = std::min(bed_size, o.queries);
  const std::vector<Vec3> bed = sorted_points(o, particles, 54321);
  std::vector<Vec3> p;
  p.reserve(o.queries);
  const double turn = 5e-6 / (o.radius + kFarthest);  // rad per step
  for (std::size_t step = 0; p.size() < o.queries; ++step) {
    const Eigen::AngleAxisd rot(turn * double(step), Vec3::UnitX());
    for (std::size_t k = 0; k < particles && p.size() < o.queries; ++k) p.push_back(rot * bed[k]);
  }
  return p;
}

struct Timing {
  double wall_ns, cpu_ns;  // per query, medians
};

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// median wall and CPU time per query over the repeats, ns
Timing time_queries(const Shape& shape, const std::vector<Vec3>& points, int threads, int repeats) {
  const double reach = kFarthest + 0.1e-3;
  std::vector<double> wall, cpu;
  for (int r = -1; r < repeats; ++r) {  // r = -1 warms caches and threads
    double sink = 0, cpu_seconds = 0;
    const auto start = std::chrono::steady_clock::now();
    const auto n = static_cast<std::ptrdiff_t>(points.size());
#pragma omp parallel num_threads(threads) reduction(+ : sink, cpu_seconds)
    {
      const double c0 = thread_cpu_seconds();
#pragma omp for schedule(static)
      for (std::ptrdiff_t k = 0; k < n; ++k) {
        SurfaceSample s;
        if (shape.sample(points[std::size_t(k)], reach, s)) sink += s.distance + s.normal.x();
      }
      cpu_seconds += thread_cpu_seconds() - c0;
    }
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r >= 0) {
      wall.push_back(t * 1e9 / double(points.size()));
      cpu.push_back(cpu_seconds * 1e9 / double(points.size()));
    }
    // keep the loop from being optimised away
    if (sink == 12345.678) std::fputs("", stderr);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

}  // namespace

std::vector<SdfBenchResult> bench_sdf(const SdfBenchOptions& o, std::ostream& out) {
  // the access patterns, all in the same shell
  std::vector<std::pair<std::string, std::vector<Vec3>>> patterns;
  patterns.emplace_back("path", path_points(o));
  {
    // the first 0.1 m of the path over and over: all of it stays in cache
    std::vector<Vec3> loop = patterns.back().second;
    for (std::size_t k = 2000; k < loop.size(); ++k) loop[k] = loop[k % 2000];
    patterns.emplace_back("loop", std::move(loop));
  }
  patterns.emplace_back("bed20k", bed_points(o, 20000));
  patterns.emplace_back("bed2k", bed_points(o, 2000));
  patterns.emplace_back("sorted", sorted_points(o, o.queries, 12345));
  std::vector<Vec3> shuffled = patterns.back().second;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937_64(7));
  patterns.emplace_back("random", std::move(shuffled));

  char line[256];
  std::snprintf(line, sizeof line,
                "sdf bench: cylinder r = %.1f mm, L = %.0f mm, %d sides; bands %.2f / %.2f mm; "
                "%zu queries per pattern, median of %d; %d cores\n",
                o.radius * 1e3, o.length * 1e3, o.segments, o.exterior_band * 1e3,
                o.interior_band * 1e3, o.queries, o.repeats, omp_get_num_procs());
  out << line;
  out << "voxel mm | build s |     MiB |      voxels | pattern |";
  for (int t : o.threads) {
    std::snprintf(line, sizeof line, " %d thr: wall  cpu ns |", t);
    out << line;
  }
  out << "\n" << std::flush;

  std::vector<SdfBenchResult> rows;
  auto measure = [&](const Shape& shape, SdfBenchResult base) {
    for (const auto& [name, points] : patterns) {
      // a grid read from the cache shows its read time, marked r
      const bool read = base.build_seconds == 0 && base.read_seconds > 0;
      if (base.voxel_size > 0)
        std::snprintf(line, sizeof line, "%8.2f | %6.2f%c | %7.1f | %11llu | %-7s |",
                      base.voxel_size * 1e3, read ? base.read_seconds : base.build_seconds,
                      read ? 'r' : ' ', double(base.memory_bytes) / (1 << 20),
                      static_cast<unsigned long long>(base.active_voxels), name.c_str());
      else
        std::snprintf(line, sizeof line, "analytic |         |         |             | %-7s |",
                      name.c_str());
      out << line << std::flush;
      for (int t : o.threads) {
        SdfBenchResult r = base;
        r.pattern = name;
        r.threads = t;
        const Timing timing = time_queries(shape, points, t, o.repeats);
        r.ns_per_query = timing.wall_ns;
        r.cpu_ns_per_query = timing.cpu_ns;
        rows.push_back(r);
        std::snprintf(line, sizeof line, " %10.1f %8.1f |", r.ns_per_query, r.cpu_ns_per_query);
        out << line << std::flush;
      }
      out << "\n";
    }
  };

  // the exact SolidCylinder first, as the floor of what a query costs
  measure(SolidCylinder(Vec3::Zero(), Vec3(o.length, 0, 0), o.radius), SdfBenchResult{});

  const TriangleMesh mesh = cylinder(o.radius, o.length, o.segments);
  for (double h : o.voxel_sizes) {
    LevelSetSettings s;
    s.voxel_size = h;
    s.exterior_band = o.exterior_band;
    s.interior_band = std::max(o.interior_band, 2 * h);  // OpenVDB needs two voxels
    LevelSet ls =
        o.cache_dir.empty() ? LevelSet::from_mesh(mesh, s) : load_or_build(mesh, s, o.cache_dir);
    SdfBenchResult base;
    base.voxel_size = h;
    base.build_seconds = ls.stats().build_seconds;
    base.read_seconds = ls.stats().read_seconds;
    base.memory_bytes = ls.stats().memory_bytes;
    base.active_voxels = ls.stats().active_voxels;
    const LevelSetShape shape(std::move(ls), "bench cylinder");
    measure(shape, base);
  }
  return rows;
}

}  // namespace screwdem
