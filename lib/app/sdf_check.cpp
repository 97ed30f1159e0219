#include "app/sdf_check.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>
#include <limits>
#include <memory>
#include <ostream>
#include <random>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/morton.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "geometry/mesh_weld.h"
#include "screws/blade_profile.h"
#include "screws/design.h"

namespace screwdem {
namespace {

constexpr std::size_t kBatch = 4096;  // candidate points per random stream

// ---- geometry helpers ----

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// distance from p to the rectangle corner + s u + t v, s, t in [0, 1] (u, v orthogonal)
double point_rectangle_distance(const Vec3& p, const Vec3& corner, const Vec3& u, const Vec3& v) {
  const Vec3 d = p - corner;
  const double s = u.squaredNorm() > 0 ? std::clamp(d.dot(u) / u.squaredNorm(), 0.0, 1.0) : 0.0;
  const double t = v.squaredNorm() > 0 ? std::clamp(d.dot(v) / v.squaredNorm(), 0.0, 1.0) : 0.0;
  return (d - s * u - t * v).norm();
}

// integer cell of p for cells of `size`, packed 21 bits per axis
std::uint64_t cell_key(long long i, long long j, long long k) {
  auto b = [](long long v) { return std::uint64_t(v + (1ll << 20)) & 0x1fffff; };
  return b(i) | b(j) << 21 | b(k) << 42;
}

std::array<long long, 3> cell_of(const Vec3& p, double size) {
  return {static_cast<long long>(std::floor(p.x() / size)),
          static_cast<long long>(std::floor(p.y() / size)),
          static_cast<long long>(std::floor(p.z() / size))};
}

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// ---- sampling: uniform in the cells that can hold band points ----

// cells of edge `size` that meet a triangle's box grown by `grow`, sorted
std::vector<std::array<long long, 3>> band_cells(const TriangleMesh& mesh, double size,
                                                 double grow) {
  std::vector<std::uint64_t> keys;
  std::unordered_map<std::uint64_t, std::array<long long, 3>> cells;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    Aabb box;
    for (int k = 0; k < 3; ++k) box.include(mesh.corner(t, k));
    const auto lo = cell_of(box.lo.array() - grow, size), hi = cell_of(box.hi.array() + grow, size);
    for (long long i = lo[0]; i <= hi[0]; ++i)
      for (long long j = lo[1]; j <= hi[1]; ++j)
        for (long long k = lo[2]; k <= hi[2]; ++k)
          cells.emplace(cell_key(i, j, k), std::array{i, j, k});
  }
  std::vector<std::array<long long, 3>> out;
  out.reserve(cells.size());
  for (const auto& [key, c] : cells) out.push_back(c);
  std::sort(out.begin(), out.end());
  return out;
}

struct Sample {
  Vec3 p;
  double exact;  // m
  Vec3 normal;   // exact gradient
  int region;
};

// one batch of candidates from its own random stream; keeps those in [inner, reach]
std::vector<Sample> draw_batch(const std::vector<std::array<long long, 3>>& cells, double size,
                               const MeshDistance& exact, const SdfRegions& regions, double inner,
                               double reach, std::uint64_t seed, std::uint64_t batch) {
  std::mt19937_64 rng(splitmix(seed ^ splitmix(batch)));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, cells.size() - 1);
  std::vector<Sample> out;
  for (std::size_t n = 0; n < kBatch; ++n) {
    const auto& c = cells[pick(rng)];
    const Vec3 p((double(c[0]) + unit(rng)) * size, (double(c[1]) + unit(rng)) * size,
                 (double(c[2]) + unit(rng)) * size);
    const MeshClosest m = exact.closest(p);
    if (m.distance < inner || m.distance > reach) continue;
    const int r = regions.classify(p, m);
    if (r < 0) continue;
    out.push_back({p, m.distance, m.normal, r});
  }
  return out;
}

// ---- statistics ----

struct Accumulator {
  std::vector<double> distance, angle;
  std::size_t points = 0, outside = 0, sign_errors = 0, missed = 0;
};

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::ceil(q * double(v.size()))) - 1;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(std::min(k, v.size() - 1)), v.end());
  return v[std::min(k, v.size() - 1)];
}

SdfErrorStats finish(const std::string& name, Accumulator& a) {
  SdfErrorStats s;
  s.name = name;
  s.points = a.points;
  s.outside_points = a.outside;
  s.sign_errors = a.sign_errors;
  s.missed_contacts = a.missed;
  auto fill = [](std::vector<double>& v, double& mean, double& p99, double& max) {
    if (v.empty()) return;
    double sum = 0;
    for (double x : v) sum += x;
    mean = sum / double(v.size());
    max = *std::max_element(v.begin(), v.end());
    p99 = percentile(v, 0.99);
  };
  fill(a.distance, s.distance_mean, s.distance_p99, s.distance_max);
  fill(a.angle, s.angle_mean, s.angle_p99, s.angle_max);
  return s;
}

// ---- timing ----

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Timing {
  double wall_ns = 0, cpu_ns = 0;  // per query, medians
};

// median ns per query of `query` over `points`, looped to at least `least` queries
template <typename Query>
Timing time_queries(const std::vector<Vec3>& points, int threads, int repeats, std::size_t least,
                    const Query& query) {
  const std::size_t loops = std::max<std::size_t>(1, (least + points.size() - 1) / points.size());
  const auto n = static_cast<std::ptrdiff_t>(points.size());
  const double queries = double(loops * points.size());
  std::vector<double> wall, cpu;
  for (int r = -1; r < repeats; ++r) {  // r = -1 warms caches and threads
    double sink = 0, cpu_seconds = 0;
    const auto t0 = std::chrono::steady_clock::now();
    // each thread its own slice, looped without barriers in between
#pragma omp parallel num_threads(threads) reduction(+ : sink, cpu_seconds)
    {
      const double c0 = thread_cpu_seconds();
      const std::ptrdiff_t nt = omp_get_num_threads(), t = omp_get_thread_num();
      const std::ptrdiff_t k0 = n * t / nt, k1 = n * (t + 1) / nt;
      for (std::size_t l = 0; l < loops; ++l)
        for (std::ptrdiff_t k = k0; k < k1; ++k) sink += query(points[std::size_t(k)]);
      cpu_seconds += thread_cpu_seconds() - c0;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (sink == 12345.678) std::fputs("", stderr);  // keep the loop
    if (r >= 0) {
      wall.push_back(s * 1e9 / queries);
      cpu.push_back(cpu_seconds * 1e9 / queries);
    }
  }
  return {median(wall), median(cpu)};
}

std::string format(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

}  // namespace

// ---- regions ----

SdfRegions edge_regions(const TriangleMesh& mesh_in, double angle_deg, double margin) {
  if (!(margin > 0))
    throw Error("sdf check: the edge margin must be positive, got " + std::to_string(margin));
  const TriangleMesh mesh = weld_exact(mesh_in);
  // every edge with its triangles, grouped by sorting
  std::vector<std::array<std::uint32_t, 3>> edges;
  for (std::uint32_t t = 0; t < mesh.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), t});
    }
  std::sort(edges.begin(), edges.end());
  auto normal = [&](std::uint32_t t) {
    return (mesh.corner(t, 1) - mesh.corner(t, 0))
        .cross(mesh.corner(t, 2) - mesh.corner(t, 0))
        .normalized();
  };
  const double cos_limit = std::cos(angle_deg * M_PI / 180);
  // sharp edges cut into pieces no longer than the margin
  struct Data {
    std::vector<std::pair<Vec3, Vec3>> pieces;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
    double margin = 0;
  };
  auto data = std::make_shared<Data>();
  data->margin = margin;
  for (std::size_t g = 0; g < edges.size();) {
    std::size_t e = g;
    while (e < edges.size() && edges[e][0] == edges[g][0] && edges[e][1] == edges[g][1]) ++e;
    const bool sharp = e - g != 2 || normal(edges[g][2]).dot(normal(edges[g + 1][2])) < cos_limit;
    if (sharp) {
      const Vec3 a = mesh.vertices[edges[g][0]], b = mesh.vertices[edges[g][1]];
      const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / margin)));
      for (int k = 0; k < n; ++k)
        data->pieces.emplace_back(a + (b - a) * (double(k) / n), a + (b - a) * (double(k + 1) / n));
    }
    g = e;
  }
  // each piece in every cell its box grown by the margin meets
  for (std::uint32_t k = 0; k < data->pieces.size(); ++k) {
    const auto& [a, b] = data->pieces[k];
    const auto lo = cell_of(a.cwiseMin(b).array() - margin, margin);
    const auto hi = cell_of(a.cwiseMax(b).array() + margin, margin);
    for (long long i = lo[0]; i <= hi[0]; ++i)
      for (long long j = lo[1]; j <= hi[1]; ++j)
        for (long long c = lo[2]; c <= hi[2]; ++c) data->cells[cell_key(i, j, c)].push_back(k);
  }
  SdfRegions r;
  r.names = {"faces", "edges"};
  r.classify = [data](const Vec3&, const MeshClosest& m) {
    const auto c = cell_of(m.point, data->margin);
    const auto it = data->cells.find(cell_key(c[0], c[1], c[2]));
    if (it == data->cells.end()) return 0;
    for (std::uint32_t k : it->second)
      if (point_segment_distance(m.point, data->pieces[k].first, data->pieces[k].second) <=
          data->margin)
        return 1;
    return 0;
  };
  return r;
}

SdfRegions screw_blade_regions(const ScrewDesign& design, double margin) {
  if (!(margin > 0))
    throw Error("sdf check: the region margin must be positive, got " + std::to_string(margin));
  struct Face {
    Vec3 corner, u, v;  // a radial rectangle: blade end or radius step
  };
  struct Data {
    ScrewDesign design;
    std::vector<BladeProfile> blades;
    std::vector<Face> ends, steps;
    double margin = 0;
  };
  auto data = std::make_shared<Data>();
  data->design = design;
  data->blades = blade_profiles(design);
  data->margin = margin;
  const double shaft = design.shaft_radius(), t = design.blade_thickness;
  // a radial rectangle at turn angle phi from radius r0 to r1, across the thickness
  auto face = [&](const BladeProfile& b, double phi, double r0, double r1) {
    const double theta = b.body_angle(phi), a = b.axial(phi);
    const Vec3 inner = design.point(r0, theta, a - 0.5 * t);
    return Face{inner, design.point(r1, theta, a - 0.5 * t) - inner, t * design.axis};
  };
  for (const BladeProfile& b : data->blades) {
    data->ends.push_back(face(b, 0, shaft, b.radius_after(0)));
    data->ends.push_back(face(b, b.total_angle, shaft, b.radius_before(b.total_angle)));
    for (double phi : b.steps()) {
      const double r0 = b.radius_before(phi), r1 = b.radius_after(phi);
      data->steps.push_back(face(b, phi, std::min(r0, r1), std::max(r0, r1)));
    }
  }
  SdfRegions regions;
  regions.names = {"faces", "rim", "root", "ends"};
  if (!data->steps.empty()) regions.names.push_back("steps");
  const int faces = 0, rim = 1, root = 2, ends = 3, steps = 4;
  regions.classify = [data](const Vec3& p, const MeshClosest& m) {
    const ScrewDesign& d = data->design;
    const double rs = d.shaft_radius(), w = data->margin;
    // cylindrical coordinates about the design's axis
    auto radial = [&](const Vec3& x, double& s) {
      s = (x - d.origin).dot(d.axis);
      return Vec3(x - d.origin - s * d.axis);
    };
    double sp = 0, sc = 0;
    if (radial(p, sp).norm() < rs) return -1;  // inside the exact shaft
    const Vec3 rc = radial(m.point, sc);
    for (const auto& f : data->ends)
      if (point_rectangle_distance(m.point, f.corner, f.u, f.v) < w) return ends;
    for (const auto& f : data->steps)
      if (point_rectangle_distance(m.point, f.corner, f.u, f.v) < w) return steps;
    const double r = rc.norm();
    const double theta = std::atan2(rc.dot(d.quarter_direction()), rc.dot(d.zero_direction));
    const BladeCrossing c = nearest_blade_crossing(data->blades, theta, sc);
    if (c.flight >= 0 && c.radius - r < w) return rim;
    if (r - rs < w) return root;
    return faces;
  };
  return regions;
}

BladeMeshDeviation blade_mesh_deviation(const ScrewDesign& d, const TriangleMesh& blade,
                                        double margin, std::size_t points, std::uint64_t seed) {
  const SdfRegions regions = screw_blade_regions(d, margin);
  const std::vector<BladeProfile> blades = blade_profiles(d);
  // triangles by area, to sample points uniformly over the surface
  std::vector<double> cumulative(blade.size());
  double total = 0;
  for (std::size_t t = 0; t < blade.size(); ++t) {
    const Vec3 a = blade.corner(t, 0);
    total += 0.5 * (blade.corner(t, 1) - a).cross(blade.corner(t, 2) - a).norm();
    cumulative[t] = total;
  }
  std::mt19937_64 rng(splitmix(seed));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> deviation;
  BladeMeshDeviation out;
  for (std::size_t n = 0; n < 20 * points && deviation.size() < points; ++n) {
    const auto t =
        std::size_t(std::lower_bound(cumulative.begin(), cumulative.end(), total * unit(rng)) -
                    cumulative.begin());
    double u = unit(rng), v = unit(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Vec3 a = blade.corner(std::min(t, blade.size() - 1), 0);
    const Vec3 q = a + u * (blade.corner(std::min(t, blade.size() - 1), 1) - a) +
                   v * (blade.corner(std::min(t, blade.size() - 1), 2) - a);
    // a face point, clear of the rim, ends, steps and the root face in the shaft
    MeshClosest m;
    m.point = q;
    const int region = regions.classify(q, m);
    if (region < 0 || (regions.names[std::size_t(region)] != "faces" &&
                       regions.names[std::size_t(region)] != "root"))
      continue;
    const double s = (q - d.origin).dot(d.axis);
    const Vec3 radial = q - d.origin - s * d.axis;
    const double r = radial.norm();
    const double theta =
        std::atan2(radial.dot(d.quarter_direction()), radial.dot(d.zero_direction));
    const BladeCrossing c = nearest_blade_crossing(blades, theta, s);
    if (c.flight < 0) continue;
    // the nearer face, and the normal distance to it (the helicoid tilts by atan(rate / r))
    const double lower = c.axial - 0.5 * d.blade_thickness,
                 upper = c.axial + 0.5 * d.blade_thickness;
    const double ds = std::abs(s - lower) < std::abs(s - upper) ? s - lower : s - upper;
    if (std::abs(ds) > 0.25 * d.blade_thickness) continue;  // not a face point after all
    const double rate = blades[std::size_t(c.flight)].axial_rate(c.phi);
    const double e = std::abs(ds) * r / std::hypot(r, rate);
    deviation.push_back(e);
    if (e > out.max) out.max = e, out.max_radius = r;
  }
  out.points = deviation.size();
  if (deviation.empty()) return out;
  double sum = 0;
  for (double e : deviation) sum += e;
  out.mean = sum / double(deviation.size());
  out.p99 = percentile(deviation, 0.99);
  return out;
}

// ---- the check ----

namespace {

// the options and the level set => the sampled range (reach, inner limit)
// and the shells' edges; refuses what cannot be checked
std::vector<double> sampled_range(const LevelSetShape& shape, const SdfRegions& regions,
                                  const SdfCheckOptions& o, SdfCheckReport& rep) {
  const LevelSetSettings& settings = shape.level_set().settings();
  const double h = settings.voxel_size;
  // the sampled range: out to the reach, in to where the interior band holds distances
  if (!(o.reach > 0))
    throw Error("sdf check: the reach must be positive, got " + std::to_string(o.reach) + " m");
  if (o.reach > shape.reach_limit() + 1e-12)
    throw Error("sdf check: the reach " + format("%.4g", o.reach * 1e3) +
                " mm is beyond the level set's reach limit " +
                format("%.4g", shape.reach_limit() * 1e3) +
                " mm (exterior band less two voxels); build it with a wider exterior band");
  rep.reach = o.reach;
  const double deepest =
      std::isfinite(settings.interior_band) ? settings.interior_band - 2 * h : 1e-3;
  rep.inner = std::isnan(o.inner) ? -std::max(deepest, 0.0) : o.inner;
  if (rep.inner > 0) throw Error("sdf check: the inner limit must be <= 0 m");
  // deeper than the interior band the level set holds no distances: every
  // region would hold no point, its errors printed as zero
  if (std::isfinite(settings.interior_band) && -rep.inner > settings.interior_band + 1e-12)
    throw Error("sdf check: the inner limit " + format("%.4g", -rep.inner * 1e3) +
                " mm is deeper than the level set holds distances (its interior band, " +
                format("%.4g", settings.interior_band * 1e3) + " mm)");
  if (regions.names.empty() || !regions.classify) throw Error("sdf check: no regions given");
  if (o.points == 0) throw Error("sdf check: the points per region must be at least 1");
  if (o.repeats < 1) throw Error("sdf check: repeats must be at least 1");
  std::vector<double> edges = o.shell_edges;
  if (edges.empty()) {
    if (rep.inner < 0) edges.push_back(rep.inner);
    for (double f : {0.0, 0.2, 0.4, 0.6, 0.75, 1.0}) edges.push_back(f * rep.reach);
  }
  for (std::size_t k = 1; k < edges.size(); ++k)
    if (!(edges[k] > edges[k - 1])) throw Error("sdf check: shell edges must increase");
  return edges;
}

// random points near the mesh => at least o.points per region, drawn in
// parallel batches and kept in batch order (the same points for any threads)
std::vector<Sample> draw_samples(const MeshDistance& exact, const SdfRegions& regions,
                                 const SdfCheckOptions& o, SdfCheckReport& rep) {
  const double size = std::max(rep.reach, -rep.inner);
  const auto cells = band_cells(exact.mesh(), size, size);
  const std::size_t nr = regions.names.size();
  const std::size_t limit = o.max_draws ? o.max_draws : 100 * o.points * nr;
  std::vector<std::vector<Sample>> kept(nr);
  std::size_t batch = 0;
  auto full = [&]() {
    for (const auto& k : kept)
      if (k.size() < o.points) return false;
    return true;
  };
  while (!full() && rep.draws < limit) {
    constexpr std::size_t block = 16;  // batches per round, whatever the threads
    std::vector<std::vector<Sample>> got(block);
    const auto nb = static_cast<std::ptrdiff_t>(block);
#pragma omp parallel for num_threads(rep.threads) schedule(dynamic, 1)
    for (std::ptrdiff_t b = 0; b < nb; ++b)
      got[std::size_t(b)] = draw_batch(cells, size, exact, regions, rep.inner, rep.reach, o.seed,
                                       batch + std::size_t(b));
    for (const auto& g : got) {
      for (const Sample& s : g)
        if (kept[std::size_t(s.region)].size() < o.points) kept[std::size_t(s.region)].push_back(s);
      rep.draws += kBatch;
    }
    batch += block;
  }

  std::vector<Sample> all;
  for (const auto& k : kept) all.insert(all.end(), k.begin(), k.end());
  return all;
}

// the level set at every point against the exact distance => errors by
// region, by shell and by both
void measure_errors(const LevelSetShape& shape, const SdfRegions& regions,
                    const std::vector<double>& edges, const std::vector<Sample>& all,
                    SdfCheckReport& rep) {
  const LevelSetSettings& settings = shape.level_set().settings();
  const std::size_t nr = regions.names.size();
  const std::size_t ns = edges.size() - 1;
  std::vector<Accumulator> by_region(nr + 1), by_shell(ns), region_shell_acc((nr + 1) * ns);
  const double tol = rep.sign_tolerance, inf = std::numeric_limits<double>::infinity();
  for (const Sample& s : all) {
    SurfaceSample ss;
    const bool got = shape.sample(s.p, inf, ss);
    // beyond the band the field only says "at least the exterior band"
    const double value = got ? ss.distance : std::max(settings.exterior_band, s.exact);
    const bool outside = s.exact > tol;
    const bool sign_error = (s.exact > tol && value < 0) || (s.exact < -tol && value >= 0);
    const bool missed = s.exact < rep.reach - tol && !(got && value < rep.reach);
    double angle = 0;
    if (outside && got)
      angle = std::acos(std::clamp(ss.normal.dot(s.normal), -1.0, 1.0)) * 180 / M_PI;
    std::size_t shell = ns;
    for (std::size_t k = 0; k < ns; ++k)
      if (s.exact >= edges[k] && s.exact <= edges[k + 1]) shell = k;
    const bool in_shell = shell < ns;
    const auto reg = std::size_t(s.region);
    for (Accumulator* a : {&by_region[reg], &by_region[nr], in_shell ? &by_shell[shell] : nullptr,
                           in_shell ? &region_shell_acc[reg * ns + shell] : nullptr,
                           in_shell ? &region_shell_acc[nr * ns + shell] : nullptr}) {
      if (!a) continue;
      ++a->points;
      a->distance.push_back(std::abs(value - s.exact));
      if (outside) {
        ++a->outside;
        if (got) a->angle.push_back(angle);
      }
      a->sign_errors += sign_error;
      a->missed += missed;
    }
  }
  for (std::size_t k = 0; k < nr; ++k)
    rep.regions.push_back(finish(regions.names[k], by_region[k]));
  rep.regions.push_back(finish("all", by_region[nr]));
  std::vector<std::string> shell_names;
  for (std::size_t k = 0; k < ns; ++k)
    shell_names.push_back(format("%+.2f", edges[k] * 1e3) + ".." +
                          format("%+.2f", edges[k + 1] * 1e3) + " mm");
  for (std::size_t k = 0; k < ns; ++k) rep.shells.push_back(finish(shell_names[k], by_shell[k]));
  rep.region_shells.resize(nr + 1);
  for (std::size_t r = 0; r <= nr; ++r)
    for (std::size_t k = 0; k < ns; ++k)
      rep.region_shells[r].push_back(
          finish(rep.regions[r].name + " " + shell_names[k], region_shell_acc[r * ns + k]));
}

// the points in 2 mm cell order, as a DEM bed holds them => ns per query of
// the level set (one thread and all) and of the exact distance
void time_costs(const LevelSetShape& shape, const MeshDistance& exact, const SdfCheckOptions& o,
                const std::vector<Sample>& all, SdfCheckReport& rep) {
  std::vector<std::pair<std::uint64_t, Vec3>> keyed;
  for (const Sample& s : all) {
    const auto c = cell_of(s.p, 2e-3);
    keyed.emplace_back(morton(std::uint64_t(c[0] + (1 << 20)), std::uint64_t(c[1] + (1 << 20)),
                              std::uint64_t(c[2] + (1 << 20))),
                       s.p);
  }
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Vec3> ordered;
  for (const auto& k : keyed) ordered.push_back(k.second);
  if (!ordered.empty()) {
    const double reach = rep.reach;
    auto level_set = [&](const Vec3& p) {
      SurfaceSample s;
      return shape.sample(p, reach, s) ? s.distance + s.normal.x() : 0.0;
    };
    rep.ns_one_thread = time_queries(ordered, 1, o.repeats, 1000000, level_set).wall_ns;
    const Timing all_threads = time_queries(ordered, rep.threads, o.repeats, 1000000, level_set);
    rep.ns_all_threads = all_threads.wall_ns;
    rep.cpu_ns_all_threads = all_threads.cpu_ns;
    std::vector<Vec3> few(ordered.begin(), ordered.begin() + std::ptrdiff_t(std::min<std::size_t>(
                                                                 ordered.size(), 20000)));
    rep.exact_ns_one_thread = time_queries(few, 1, 1, 0, [&](const Vec3& p) {
                                return exact.closest(p).distance;
                              }).wall_ns;
  }
}

}  // namespace

// The check in stages: the range, the points, their errors, the cost.
SdfCheckReport check_sdf(const LevelSetShape& shape, const MeshDistance& exact,
                         const SdfRegions& regions, const SdfCheckOptions& o) {
  const LevelSet& ls = shape.level_set();
  const LevelSetSettings& settings = ls.settings();
  const double h = settings.voxel_size;
  SdfCheckReport rep;
  rep.voxel_size = h;
  rep.exterior_band = settings.exterior_band;
  rep.interior_band = settings.interior_band;
  rep.triangles = exact.mesh().size();
  rep.active_voxels = ls.stats().active_voxels;
  rep.grid_bytes = ls.stats().memory_bytes;
  rep.table_bytes = shape.table_bytes();
  rep.build_seconds = ls.stats().build_seconds;
  rep.read_seconds = ls.stats().read_seconds;
  rep.threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  rep.sign_tolerance = o.sign_tolerance * h;

  const std::vector<double> edges = sampled_range(shape, regions, o, rep);
  const std::vector<Sample> all = draw_samples(exact, regions, o, rep);
  measure_errors(shape, regions, edges, all, rep);
  time_costs(shape, exact, o, all, rep);
  return rep;
}

// ---- output ----

void print_sdf_report(const SdfCheckReport& r, std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof line,
                "level set: voxel %.3f mm, bands +%.2f / -%.2f mm, %llu voxels, %.1f MiB grid + "
                "%.1f MiB table, %s %.2f s; mesh of %zu triangles\n",
                r.voxel_size * 1e3, r.exterior_band * 1e3, r.interior_band * 1e3,
                static_cast<unsigned long long>(r.active_voxels), double(r.grid_bytes) / (1 << 20),
                double(r.table_bytes) / (1 << 20), r.build_seconds > 0 ? "built in" : "read in",
                r.build_seconds > 0 ? r.build_seconds : r.read_seconds, r.triangles);
  out << line;
  std::snprintf(line, sizeof line,
                "points: exact distance from %+.2f to %+.2f mm (the contact reach), %zu drawn; "
                "sign tolerance %.1f um\n\n",
                r.inner * 1e3, r.reach * 1e3, r.draws, r.sign_tolerance * 1e6);
  out << line;
  auto table = [&](const char* title, const std::vector<SdfErrorStats>& rows) {
    std::snprintf(line, sizeof line, "%-18s %7s | %-22s | %-20s | %5s | %6s\n", title, "points",
                  "distance error (um)", "normal error (deg)", "sign", "missed");
    out << line;
    std::snprintf(line, sizeof line, "%-18s %7s | %6s %7s %7s | %5s %6s %6s | %5s | %6s\n", "", "",
                  "mean", "p99", "max", "mean", "p99", "max", "err", "cont.");
    out << line;
    for (const SdfErrorStats& s : rows) {
      std::snprintf(line, sizeof line,
                    "%-18s %7zu | %6.2f %7.2f %7.2f | %5.2f %6.2f %6.2f | %5zu | %6zu\n",
                    s.name.c_str(), s.points, s.distance_mean * 1e6, s.distance_p99 * 1e6,
                    s.distance_max * 1e6, s.angle_mean, s.angle_p99, s.angle_max, s.sign_errors,
                    s.missed_contacts);
      out << line;
    }
    out << "\n";
  };
  table("region", r.regions);
  table("shell", r.shells);
  if (!r.region_shells.empty() && !r.shells.empty()) {
    std::vector<SdfErrorStats> contact;
    for (const auto& row : r.region_shells) {
      contact.push_back(row.back());
      contact.back().name = row.back().name.substr(0, row.back().name.find(' '));
    }
    out << "where contacts read it: the outermost shell, " << r.shells.back().name << "\n";
    table("region", contact);
  }
  std::snprintf(line, sizeof line,
                "query (value + gradient, points in 2 mm cell order): %.1f ns on 1 thread; on %d "
                "threads %.1f ns wall / query, %.1f ns CPU / query; exact mesh distance %.0f ns\n",
                r.ns_one_thread, r.threads, r.ns_all_threads, r.cpu_ns_all_threads,
                r.exact_ns_one_thread);
  out << line;
}

void write_sdf_csv(const SdfCheckReport& r, const std::string& path) {
  std::ostringstream f;
  f << "kind,name,points,outside_points,distance_mean_m,distance_p99_m,distance_max_m,"
       "angle_mean_deg,angle_p99_deg,angle_max_deg,sign_errors,missed_contacts,voxel_size_m,"
       "exterior_band_m,interior_band_m,reach_m,inner_m,triangles,active_voxels,grid_bytes,"
       "table_bytes,build_s,read_s,ns_one_thread,ns_all_threads,cpu_ns_all_threads,threads,"
       "exact_ns_one_thread\n";
  char line[1024];
  auto rows = [&](const char* kind, const std::vector<SdfErrorStats>& v) {
    for (const SdfErrorStats& s : v) {
      std::snprintf(line, sizeof line,
                    "%s,%s,%zu,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%zu,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,"
                    "%zu,%llu,%llu,%llu,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g\n",
                    kind, s.name.c_str(), s.points, s.outside_points, s.distance_mean,
                    s.distance_p99, s.distance_max, s.angle_mean, s.angle_p99, s.angle_max,
                    s.sign_errors, s.missed_contacts, r.voxel_size, r.exterior_band,
                    r.interior_band, r.reach, r.inner, r.triangles,
                    static_cast<unsigned long long>(r.active_voxels),
                    static_cast<unsigned long long>(r.grid_bytes),
                    static_cast<unsigned long long>(r.table_bytes), r.build_seconds, r.read_seconds,
                    r.ns_one_thread, r.ns_all_threads, r.cpu_ns_all_threads, r.threads,
                    r.exact_ns_one_thread);
      f << line;
    }
  };
  rows("region", r.regions);
  rows("shell", r.shells);
  for (const auto& row : r.region_shells) rows("region_shell", row);
  write_file_atomically(path, f.str());
}

}  // namespace screwdem
