// `screwdem screw generate|info|preview`: screw designs to meshes and pictures.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "core/error.h"
#include "geometry/mesh_check.h"
#include "io/mesh_io.h"
#include "screws/blade_mesh.h"
#include "screws/design.h"
#include "screws/preview.h"
#include "screws/screw_metrics.h"
#include "io/builtin_designs.h"
#include "io/scene_file.h"
#include "feeder/feeder.h"
#include "feeder/mesh_screw.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

void print_design_integrals(const ScrewDesign& d) {
  const BladeIntegrals b = blade_integrals(d);
  const ScrewIntegrals s = screw_integrals(d);
  std::printf(
      "  blade area per pitch %.1f mm^2 (blade projected on a plane normal to the axis, "
      "%.4g pitches)\n",
      b.area_per_pitch * 1e6, b.turns);
  std::printf("  design (exact):  volume %.6g m^3 (blade %.6g m^3), surface area %.6g m^2\n",
              s.volume, b.volume, s.area);
}

void add_generate(CLI::App& screw) {
  auto* cmd = screw.add_subcommand("generate",
                                   "Mesh a screw design: shaft and blades as one closed surface");
  auto design_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto res = std::make_shared<MeshResolution>();
  cmd->add_option("design", *design_path, "Design: a built-in name (A, B, C, D) or a design file (TOML)")
      ->required();
  cmd->add_option("-o,--out", *out, "Mesh file to write: .stl (binary), .obj or .ply")->required();
  cmd->add_option("--facets-per-turn", res->facets_per_turn, "Angular samples per turn")
      ->check(CLI::Range(8, 100000))
      ->capture_default_str();
  cmd->add_option("--radial-divisions", res->radial_divisions,
                  "Blade face divisions from shaft to tip")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--thickness-divisions", res->thickness_divisions,
                  "Divisions across the blade thickness")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--shaft-spacing", res->shaft_spacing,
                  "Longest shaft edge along the axis (m; 0: none)")
      ->check(finite_range(0.0, 1.0))->capture_default_str();
  auto feeder_scene = std::make_shared<std::string>();
  auto shells = std::make_shared<bool>(false);
  cmd->add_option("--feeder", *feeder_scene,
                  "Scene file: fit the design to its [feeder] casing as the feeder builds it, "
                  "written along +x from x = 0 (the default screw_origin of a mesh screw)");
  cmd->add_flag("--shells", *shells,
                "Write the blade(s) and the shaft as separate closed shells (a feeder makes "
                "each its own wall part, as for its generated screw)");
  cmd->callback([=]() {
    ScrewDesign d = design_by_name_or_file(*design_path);
    const MeshFormat format = mesh_format_for(*out);  // refuse a bad name before the work
    if (!feeder_scene->empty()) {
      const FeederDimensions dims = read_setup_file(*feeder_scene).feeder.dimensions;
      d = fit_to_casing(d, dims);
      d.origin = Vec3(dims.bin_length, 0, 0);  // the screw's start at x = 0
    }
    const auto t0 = std::chrono::steady_clock::now();
    ScrewMesh m = generate_screw_mesh(d, *res);
    if (*shells) {
      ScrewMesh blade = generate_blade_mesh(d, *res);
      const TriangleMesh shaft = generate_shaft_mesh(d, blade.shaft_angles, *res);
      const auto base = static_cast<std::uint32_t>(blade.mesh.vertices.size());
      blade.mesh.vertices.insert(blade.mesh.vertices.end(), shaft.vertices.begin(), shaft.vertices.end());
      for (const auto& t : shaft.triangles) blade.mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
      m.mesh = std::move(blade.mesh);
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    write_mesh(m.mesh, *out, format);
    const MeshIntegrals mi = mesh_integrals(m.mesh);
    std::printf("screwdem screw generate: design '%s' (%s)\n", d.name.c_str(),
                design_path->c_str());
    std::printf("  mesh: %zu triangles, %zu vertices, %d facets per turn, generated in %.1f ms\n",
                m.mesh.size(), m.mesh.vertices.size(), res->facets_per_turn, ms);
    print_design_integrals(d);
    if (*shells)
      std::printf("  mesh: two shells, blade(s) and shaft: volume %.6g m^3, surface area %.6g m^2\n",
                  mi.volume, mi.area);
    else
      std::printf("  mesh:            volume %.6g m^3 (blade %.6g m^3), surface area %.6g m^2\n",
                  mi.volume, mi.volume - m.shaft_volume, mi.area);
    std::printf("wrote %s\n", out->c_str());
  });
}

void add_info(CLI::App& screw) {
  auto* cmd = screw.add_subcommand(
      "info", "Check a mesh file: watertight, orientation, volume, area, bounds");
  auto path = std::make_shared<std::string>();
  auto design_path = std::make_shared<std::string>();
  auto options = std::make_shared<MeshImportOptions>();
  cmd->add_option("mesh", *path, "Mesh file (.stl, .obj, .ply)")->required();
  cmd->add_option("-d,--design", *design_path,
                  "Design file: also print its blade area per pitch and check that the mesh "
                  "surrounds its axis");
  cmd->add_option("--scale", options->scale, "Metres per file unit (1e-3 for a file in mm)")
      ->check(finite_range(1e-9, 1e9))
      ->capture_default_str();
  // status PROBLEMS is bad input: exit 1 with or without --check (kept so
  // that scripts written for it still run)
  // (a flag of no variable: nothing reads it, and a variable bound here must
  // live as long as the app, as the callback keeps the others alive)
  cmd->add_flag("--check")->description("Exit with status 1 when the mesh has problems (always so)");
  auto by_shell = std::make_shared<bool>(false);
  cmd->add_flag("--shells", *by_shell,
                "Check each closed shell on its own, as a feeder's mesh screw is checked "
                "(shells may pass through each other: a blade sunk into its shaft)");
  cmd->callback([=]() {
    const TriangleMesh mesh = read_mesh(*path, *options);
    MeshReport r = check_mesh(mesh);
    std::size_t shell_count = 0;
    if (*by_shell) {
      // the whole file's counts and integrals, each shell's problems
      const std::vector<TriangleMesh> shells = split_shells(mesh);
      r.problems.clear();
      r.intersecting_pairs = 0;
      for (std::size_t k = 0; k < shells.size(); ++k) {
        const MeshReport s = check_mesh(shells[k]);
        r.intersecting_pairs += s.intersecting_pairs;
        for (const std::string& p : s.problems)
          r.problems.push_back("shell " + std::to_string(k + 1) + " of " + std::to_string(shells.size()) + ": " + p);
      }
      shell_count = shells.size();
    }
    std::printf("screwdem screw info: %s\n", path->c_str());
    std::printf("  %zu triangles, %zu vertices\n", r.triangles, r.vertices);
    if (*by_shell) std::printf("  %zu shells (edge-connected parts), each checked on its own\n", shell_count);
    const bool closed = r.boundary_edges == 0 && r.non_manifold_edges == 0;
    std::printf("  watertight: %s (%zu boundary edges, %zu non-manifold edges)\n",
                closed ? "yes" : "NO", r.boundary_edges, r.non_manifold_edges);
    std::printf(
        "  orientation: %s (%zu inconsistent edges)\n",
        r.inconsistent_edges ? "INCONSISTENT" : (r.inward ? "INWARD (inside out)" : "outward"),
        r.inconsistent_edges);
    std::printf("  degenerate triangles %zu, duplicate triangles %zu\n", r.degenerate_triangles,
                r.duplicate_triangles);
    std::printf("  self-intersection: %s (%zu intersecting pairs of triangles)\n",
                r.intersecting_pairs ? "YES" : "none", r.intersecting_pairs);
    // the integral is a solid's volume only for a closed, consistent surface
    // that does not pass through itself
    const bool solid = closed && r.inconsistent_edges == 0 && r.intersecting_pairs == 0 &&
                       r.invalid_triangles == 0;
    if (solid)
      std::printf("  volume %.6g m^3, area %.6g m^2\n", r.volume, r.area);
    else
      std::printf(
          "  volume: NONE, the surface bounds no solid (the integral over its triangles is "
          "%.6g m^3), area %.6g m^2\n",
          r.volume, r.area);
    std::printf("  bounds [%.6g, %.6g, %.6g] to [%.6g, %.6g, %.6g] m\n", r.bounds.lo.x(),
                r.bounds.lo.y(), r.bounds.lo.z(), r.bounds.hi.x(), r.bounds.hi.y(),
                r.bounds.hi.z());
    if (!design_path->empty()) {
      const ScrewDesign d = design_by_name_or_file(*design_path);
      std::printf("  design '%s' (%s):\n", d.name.c_str(), design_path->c_str());
      print_design_integrals(d);
      const std::string axis = check_encloses_axis(mesh, d.origin, d.axis);
      if (!axis.empty())
        r.problems.push_back(axis);
      else
        std::printf("  the mesh surrounds the design's axis\n");
    }
    for (const std::string& p : r.problems) std::printf("  problem: %s\n", p.c_str());
    std::printf("  status: %s\n", r.problems.empty() ? "ok" : "PROBLEMS");
    if (!r.problems.empty()) throw Error("mesh '" + *path + "' has problems (listed above)");
  });
}

void add_preview(CLI::App& screw) {
  auto* cmd = screw.add_subcommand(
      "preview", "Draw a design (tip heights along the axis, radius round the turn)");
  auto design_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("design", *design_path, "Design: a built-in name (A, B, C, D) or a design file (TOML)")->required();
  cmd->add_option("-o,--out", *out, "PNG file to write")->required();
  cmd->callback([=]() {
    const ScrewDesign d = design_by_name_or_file(*design_path);
    write_preview_png(d, *out);
    std::printf("screwdem screw preview: design '%s', blade area per pitch %.1f mm^2\nwrote %s\n",
                d.name.c_str(), blade_area_per_pitch(d) * 1e6, out->c_str());
  });
}

}  // namespace

void add_screw_command(CLI::App& app) {
  auto* screw = app.add_subcommand(
      "screw", "Screw designs: generate meshes, check mesh files, draw previews");
  screw->require_subcommand(1);
  add_generate(*screw);
  add_info(*screw);
  add_preview(*screw);
}

}  // namespace screwdem::cli
