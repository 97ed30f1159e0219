#include "geometry/level_set_bench.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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

// uniform in the shell, ordered by 2 mm cells
std::vector<Vec3> sorted_points(const SdfBenchOptions& o) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::pair<std::uint64_t, Vec3>> keyed(o.queries);
  const double cell = 2e-3, offset = o.radius + kFarthest;
  for (auto& [key, p] : keyed) {
    const double x = o.length * unit(rng), a = 2 * M_PI * unit(rng);
    // uniform in volume: radius squared uniform
    const double r0 = o.radius + kNearest, r1 = o.radius + kFarthest;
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

// median wall time per query over the repeats, ns
double time_queries(const Shape& shape, const std::vector<Vec3>& points, int threads, int repeats) {
  const double reach = kFarthest + 0.1e-3;
  std::vector<double> ns;
  for (int r = -1; r < repeats; ++r) {  // r = -1 warms caches and threads
    double sink = 0;
    const auto start = std::chrono::steady_clock::now();
    const auto n = static_cast<std::ptrdiff_t>(points.size());
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : sink)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      SurfaceSample s;
      if (shape.sample(points[std::size_t(k)], reach, s)) sink += s.distance + s.normal.x();
    }
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r >= 0) ns.push_back(t * 1e9 / double(points.size()));
    // keep the loop from being optimised away
    if (sink == 12345.678) std::fputs("", stderr);
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

}  // namespace

std::vector<SdfBenchResult> bench_sdf(const SdfBenchOptions& o, std::ostream& out) {
  // the three access patterns over the same shell
  std::vector<std::pair<std::string, std::vector<Vec3>>> patterns;
  patterns.emplace_back("path", path_points(o));
  patterns.emplace_back("sorted", sorted_points(o));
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
    std::snprintf(line, sizeof line, " ns/query %d thr |", t);
    out << line;
  }
  out << "\n" << std::flush;

  std::vector<SdfBenchResult> rows;
  auto measure = [&](const Shape& shape, SdfBenchResult base) {
    for (const auto& [name, points] : patterns) {
      if (base.voxel_size > 0)
        std::snprintf(line, sizeof line, "%8.2f | %7.2f | %7.1f | %11llu | %-7s |",
                      base.voxel_size * 1e3, base.build_seconds,
                      double(base.memory_bytes) / (1 << 20),
                      static_cast<unsigned long long>(base.active_voxels), name.c_str());
      else
        std::snprintf(line, sizeof line, "analytic |         |         |             | %-7s |",
                      name.c_str());
      out << line << std::flush;
      for (int t : o.threads) {
        SdfBenchResult r = base;
        r.pattern = name;
        r.threads = t;
        r.ns_per_query = time_queries(shape, points, t, o.repeats);
        rows.push_back(r);
        std::snprintf(line, sizeof line, " %15.1f |", r.ns_per_query);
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
    base.memory_bytes = ls.stats().memory_bytes;
    base.active_voxels = ls.stats().active_voxels;
    const LevelSetShape shape(std::move(ls), "bench cylinder");
    measure(shape, base);
  }
  return rows;
}

}  // namespace screwdem
