// `screwdem study voxel` and `screwdem study mesh`: what the screw's
// geometry costs and buys. The voxel study builds the blade's level set at
// each voxel size and checks it against the exact mesh distance where
// particle contacts read it (sdf_check.h); the force error follows from the
// distance error through Hertz's F ~ overlap^1.5. The mesh study meshes the
// blade at each resolution and measures how far it lies from the design.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "geometry/mesh_distance.h"
#include "app/sdf_check.h"
#include "io/builtin_designs.h"
#include "io/wall_shapes.h"
#include "screws/blade_mesh.h"
#include "screws/design.h"
#include "tools/commands.h"
#include "tools/study_table.h"

namespace screwdem::cli {
namespace {

struct VoxelStudy {
  std::string design = "A";
  std::vector<double> voxels_mm{2.0, 1.0, 0.667, 0.4, 0.3, 0.2};
  int facets_per_turn = 128;
  double reach_mm = 2.44;  // radius + skin + cohesion range of the study's particles
  // overlaps at which the force error is stated: a particle pressed lightly
  // (a bed's weight: a few um) and one driven by the blade (100 um)
  std::vector<double> overlaps_um{10.0, 100.0};
  std::size_t points = 4000;  // per region
  std::string out = "study-voxel";
};

// relative Hertz force error at overlap `delta` when the distance is off by `e`
double force_error(double delta, double e) { return std::pow(1.0 + e / delta, 1.5) - 1.0; }

void run_voxel_study(const VoxelStudy& o) {
  const ScrewDesign design = design_by_name_or_file(o.design);
  MeshResolution res;
  res.facets_per_turn = o.facets_per_turn;
  const TriangleMesh blade = generate_blade_mesh(design, res).mesh;
  const MeshDistance exact(blade);
  const SdfRegions regions = screw_blade_regions(design, 0.5e-3);
  const std::string cache = level_set_cache_dir();
  std::printf(
      "screwdem study voxel: blade of design '%s', %d facets per turn, %zu triangles; contacts "
      "read the field out to %.2f mm; force errors at fixed overlaps (F ~ overlap^1.5); level "
      "sets from the cache %s (built when missing)\n\n",
      design.name.c_str(), o.facets_per_turn, blade.size(), o.reach_mm, cache.c_str());
  StudyTable t;
  t.title = "blade level set: contact-shell errors against cost, per voxel";
  t.columns = {"voxel_mm", "dist_p99_um", "dist_max_um", "normal_p99_deg"};
  for (double d : o.overlaps_um)
    t.columns.push_back("force_err_" + std::to_string(static_cast<int>(d)) + "um");
  for (const char* c : {"sign_errors", "missed", "build_or_read_s", "grid_MiB", "ns_query_1thr"})
    t.columns.push_back(c);
  for (double v : o.voxels_mm) {
    LevelSetSettings ls;
    ls.voxel_size = v * 1e-3;
    ls.exterior_band = 1.1 * o.reach_mm * 1e-3 + 3 * ls.voxel_size;
    ls.interior_band = std::max(1e-3, 3 * ls.voxel_size);
    const auto t0 = std::chrono::steady_clock::now();
    const LevelSet grid = load_or_build(blade, ls, cache);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const LevelSetShape shape(grid, "blade");
    SdfCheckOptions co;
    co.reach = o.reach_mm * 1e-3;
    co.points = o.points;
    co.repeats = 3;
    const SdfCheckReport r = check_sdf(shape, exact, regions, co);
    const SdfErrorStats& contact = r.region_shells.back().back();  // all regions, outermost shell
    const SdfErrorStats& all = r.regions.back();
    std::vector<double> row{v, contact.distance_p99 * 1e6, contact.distance_max * 1e6,
                            contact.angle_p99};
    for (double d : o.overlaps_um) row.push_back(force_error(d * 1e-6, contact.distance_p99));
    for (double x : {static_cast<double>(all.sign_errors), static_cast<double>(all.missed_contacts),
                     seconds, (r.grid_bytes + r.table_bytes) / 1048576.0, r.ns_one_thread})
      row.push_back(x);
    t.rows.push_back(row);
    std::printf("  %.3f mm done\n", v);
    std::fflush(stdout);
  }
  t.print();
  const int memory = static_cast<int>(t.columns.size()) - 2;
  t.save(o.out, "voxel", memory, {1, 4, 5});
}

struct MeshStudy {
  std::string design = "A";
  std::vector<int> facets{32, 64, 128, 256, 512};
  std::string out = "study-mesh";
};

void run_mesh_study(const MeshStudy& o) {
  const ScrewDesign design = design_by_name_or_file(o.design);
  std::printf(
      "screwdem study mesh: blade of design '%s'; the mesh's distance from the exact helicoid "
      "faces\n\n",
      design.name.c_str());
  StudyTable t;
  t.title = "blade mesh: deviation from the design against cost, per resolution";
  t.columns = {"facets_per_turn", "triangles",  "dev_mean_um",   "dev_p99_um",
               "dev_max_um",      "generate_s", "exact_query_ns"};
  for (int f : o.facets) {
    MeshResolution res;
    res.facets_per_turn = f;
    const auto t0 = std::chrono::steady_clock::now();
    const TriangleMesh blade = generate_blade_mesh(design, res).mesh;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const BladeMeshDeviation d = blade_mesh_deviation(design, blade, 0.5e-3, 50000);
    // the exact distance query's cost grows with the triangle count (BVH depth)
    const MeshDistance exact(blade);
    const int queries = 20000;
    const auto q0 = std::chrono::steady_clock::now();
    double sink = 0;
    const Aabb& b = exact.bounds();
    for (int k = 0; k < queries; ++k) {
      const double a = 0.37 * k, x = b.lo.x() + (b.hi.x() - b.lo.x()) * k / queries;
      sink += exact.closest(Vec3(x, 0.021 * std::cos(a), 0.021 * std::sin(a))).distance;
    }
    const double ns = std::chrono::duration<double>(std::chrono::steady_clock::now() - q0).count() /
                      queries * 1e9;
    if (!std::isfinite(sink)) std::printf("(non-finite distance)\n");
    t.rows.push_back({static_cast<double>(f), static_cast<double>(blade.size()), d.mean * 1e6,
                      d.p99 * 1e6, d.max * 1e6, seconds, ns});
  }
  t.print();
  t.save(o.out, "mesh", 1, {3, 4});
}

}  // namespace

void add_study_geometry_commands(CLI::App& study) {
  auto v = std::make_shared<VoxelStudy>();
  auto* cmd = study.add_subcommand("voxel",
                                   "Blade level set per voxel: distance, normal and force errors "
                                   "against build time, memory, ns per query");
  cmd->add_option("design", v->design, "Design (built-in name or file)")->capture_default_str();
  cmd->add_option("--voxels", v->voxels_mm, "Voxel sizes, mm")
      ->check(finite_range(1e-3, 100.0))->capture_default_str();
  cmd->add_option("--facets-per-turn", v->facets_per_turn, "Blade mesh resolution")
      ->capture_default_str();
  cmd->add_option("--points", v->points, "Sample points per region")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--overlaps", v->overlaps_um, "Overlaps at which the force error is stated, um")
      ->check(finite_range(1e-3, 1e4))->capture_default_str();
  cmd->add_option("--out", v->out, "Folder for the CSV table and the plot")->capture_default_str();
  cmd->callback([v]() { run_voxel_study(*v); });

  auto m = std::make_shared<MeshStudy>();
  auto* mc = study.add_subcommand(
      "mesh", "Blade mesh per facets per turn: deviation from the design against size and cost");
  mc->add_option("design", m->design, "Design (built-in name or file)")->capture_default_str();
  mc->add_option("--facets", m->facets, "Facets per turn")->capture_default_str();
  mc->add_option("--out", m->out, "Folder for the CSV table and the plot")->capture_default_str();
  mc->callback([m]() { run_mesh_study(*m); });
}

}  // namespace screwdem::cli
