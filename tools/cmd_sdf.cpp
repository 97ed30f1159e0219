// `screwdem sdf build|check`: meshes and screw designs to level sets (.vdb),
// and how well a level set stands for its mesh.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "geometry/mesh_check.h"
#include "geometry/mesh_distance.h"
#include "app/sdf_check.h"
#include "io/builtin_designs.h"
#include "io/mesh_io.h"
#include "io/wall_shapes.h"
#include "screws/blade_mesh.h"
#include "screws/design.h"
#include "tools/commands.h"

namespace screwdem::cli {
namespace {

// a length with an optional unit: "0.2mm", "200um", "2e-4" or "2e-4m", in metres
double parse_length(const std::string& text, const char* option) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw CLI::ValidationError(option, "expected a length such as 0.2mm or 2e-4 (m), got '" +
                                           text + "'");
  }
  const std::string unit = text.substr(used);
  double scale = 1;
  if (unit == "mm")
    scale = 1e-3;
  else if (unit == "um")
    scale = 1e-6;
  else if (!unit.empty() && unit != "m")
    throw CLI::ValidationError(option, "unknown unit '" + unit + "' in '" + text +
                                           "'; expected m, mm or um (no unit: m)");
  if (!std::isfinite(v)) throw CLI::ValidationError(option, "'" + text + "' is not finite");
  return v * scale;
}

// a length that must be above zero (a reach), or at least zero (a margin)
double parse_length_above(const std::string& text, const char* option, bool zero_allowed) {
  const double v = parse_length(text, option);
  if (v > 0 || (zero_allowed && v == 0)) return v;
  throw CLI::ValidationError(option, std::string("expected a length ") +
                                         (zero_allowed ? "of 0 or more" : "above 0") + ", got '" +
                                         text + "'");
}

// where the mesh comes from, and the options both commands share
struct Source {
  std::string spec;           // design name, design file or mesh file
  std::string units = "m";    // mesh files
  std::string axis = "x";     // mesh files: the file's axis that becomes x
  int facets_per_turn = 128;  // designs
  int radial_divisions = 4;   // designs
  bool whole = false;         // designs: shaft + blade instead of the blade alone
  std::string voxel = "0.2mm";
  std::string band;  // EXTERIOR[,INTERIOR]; empty: the scenes' rule
  std::string reach = "2.44mm";
  bool renormalize = false;
  bool no_exact_band = false;
};

struct Loaded {
  TriangleMesh mesh;
  std::string what;  // one line for the report
  bool is_design = false;
  ScrewDesign design;
};

bool is_mesh_file(const std::string& spec) {
  const std::string ext = std::filesystem::path(spec).extension().string();
  return ext == ".stl" || ext == ".STL" || ext == ".obj" || ext == ".OBJ" || ext == ".ply" ||
         ext == ".PLY";
}

Loaded load_source(const Source& s) {
  Loaded l;
  if (is_mesh_file(s.spec)) {
    MeshImportOptions o;
    o.scale = s.units == "mm" ? 1e-3 : 1.0;
    o.axis = s.axis;
    l.mesh = read_mesh(s.spec, o);
    const MeshReport report = check_mesh(l.mesh);
    if (!report.ok()) {
      std::string what = s.spec + ": the mesh cannot become a level set:";
      for (const std::string& p : report.problems) what += "\n  " + p;
      throw Error(what);
    }
    l.what = "mesh " + s.spec + " (" + s.units + ", axis " + s.axis + " as x)";
    return l;
  }
  l.is_design = true;
  l.design = design_by_name_or_file(s.spec);
  MeshResolution res;
  res.facets_per_turn = s.facets_per_turn;
  res.radial_divisions = s.radial_divisions;
  l.mesh =
      s.whole ? generate_screw_mesh(l.design, res).mesh : generate_blade_mesh(l.design, res).mesh;
  l.what = std::string(s.whole ? "shaft and blade" : "blade") + " of design '" + l.design.name +
           "' (" + s.spec + "), " + std::to_string(s.facets_per_turn) + " facets per turn";
  return l;
}

// voxel and bands: the exterior band by the scenes' rule unless given
LevelSetSettings settings_of(const Source& s) {
  LevelSetSettings ls;
  ls.voxel_size = parse_length(s.voxel, "--voxel");
  if (!(ls.voxel_size > 0))
    throw CLI::ValidationError("--voxel", "expected a positive length, got '" + s.voxel + "'");
  const double reach = parse_length_above(s.reach, "--reach", false);
  ls.exterior_band = 1.1 * reach + 3 * ls.voxel_size;
  ls.interior_band = 1e-3;
  if (!s.band.empty()) {
    const auto comma = s.band.find(',');
    if (comma != std::string::npos && s.band.find(',', comma + 1) != std::string::npos)
      throw CLI::ValidationError("--band", "expected EXTERIOR[,INTERIOR], two lengths at most, "
                                           "got '" + s.band + "'");
    ls.exterior_band = parse_length(s.band.substr(0, comma), "--band");
    if (comma != std::string::npos)
      ls.interior_band = parse_length(s.band.substr(comma + 1), "--band");
  }
  ls.interior_band = std::max(ls.interior_band, 2 * ls.voxel_size);
  ls.renormalize = s.renormalize;
  ls.exact_band = !s.no_exact_band;
  return ls;
}

void add_source_options(CLI::App& cmd, Source& s) {
  cmd.add_option("source", s.spec,
                 "A built-in design (A, B, C, D), a design file (.toml) or a mesh file (.stl, "
                 ".obj, .ply)")
      ->required();
  cmd.add_option("--voxel", s.voxel, "Voxel edge, e.g. 0.2mm or 2e-4 (m)")->capture_default_str();
  cmd.add_option("--band", s.band,
                 "EXTERIOR[,INTERIOR] band widths, e.g. 3mm,1mm (default: 1.1 reach + 3 voxels, "
                 "and 1mm: what scenes build)");
  cmd.add_option("--reach", s.reach,
                 "Contact reach: particle radius + skin + cohesion range (the feeder: 2 + 0.4 + "
                 "0.04 mm)")
      ->capture_default_str();
  cmd.add_option("--units", s.units, "Units of a mesh file")
      ->check(CLI::IsMember({"m", "mm"}))
      ->capture_default_str();
  cmd.add_option("--axis", s.axis, "The mesh file's axis that becomes x (the screw axis)")
      ->check(CLI::IsMember({"x", "y", "z"}))
      ->capture_default_str();
  cmd.add_option("--facets-per-turn", s.facets_per_turn, "Design mesh: angular samples per turn")
      ->check(CLI::Range(8, 100000))->capture_default_str();
  cmd.add_option("--radial-divisions", s.radial_divisions,
                 "Design mesh: divisions of the blade faces from shaft to tip")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd.add_flag("--whole", s.whole,
               "Design: the whole screw (shaft and blade) instead of the blade that scenes use "
               "beside an exact shaft");
  cmd.add_flag("--renormalize", s.renormalize,
               "OpenVDB's renormalisation pass (off for clean meshes)");
  cmd.add_flag("--no-exact-band", s.no_exact_band, "Keep OpenVDB's band distances (no exact pass)");
}

void add_build(CLI::App& sdf) {
  auto* cmd = sdf.add_subcommand("build", "Mesh or design to a level set (.vdb file)");
  auto s = std::make_shared<Source>();
  auto out = std::make_shared<std::string>();
  add_source_options(*cmd, *s);
  cmd->add_option("-o,--out", *out, ".vdb file to write")->required();
  cmd->callback([s, out]() {
    const LevelSetSettings settings = settings_of(*s);
    const Loaded l = load_source(*s);
    const LevelSet ls = LevelSet::from_mesh(l.mesh, settings);
    ls.save(*out);
    const LevelSetShape shape(ls);
    std::printf("screwdem sdf build: %s, %zu triangles\n", l.what.c_str(), l.mesh.size());
    std::printf("  voxel %.3f mm, bands +%.3f / -%.3f mm, %llu voxels, %.1f MiB, built in %.2f s\n",
                settings.voxel_size * 1e3, settings.exterior_band * 1e3,
                settings.interior_band * 1e3,
                static_cast<unsigned long long>(ls.stats().active_voxels),
                double(ls.stats().memory_bytes) / (1 << 20), ls.stats().build_seconds);
    std::printf("  contacts read to %.3f mm from the surface (exterior band less two voxels)\n",
                shape.reach_limit() * 1e3);
    std::printf("wrote %s\n", out->c_str());
  });
}

struct CheckOptions {
  std::string vdb;
  bool cache = false;
  std::string margin = "0.5mm";
  double edge_angle = 20;
  std::string csv;
  std::string inner;
  SdfCheckOptions check;
};

void add_check(CLI::App& sdf) {
  auto* cmd = sdf.add_subcommand(
      "check", "Level set against the exact mesh distance: errors per region, cost per query");
  auto s = std::make_shared<Source>();
  auto c = std::make_shared<CheckOptions>();
  add_source_options(*cmd, *s);
  cmd->add_option("--points", c->check.points, "Sample points per region")
      ->check(CLI::Range(1, 10000000))
      ->capture_default_str();
  cmd->add_option("--margin", c->margin,
                  "How near a feature (rim, root, end, step, sharp edge) a closest point counts "
                  "as that region")
      ->capture_default_str();
  cmd->add_option("--edge-angle", c->edge_angle,
                  "Mesh file: an edge is sharp when its faces' normals differ by more (degrees)")
      ->check(finite_range(0.0, 180.0))
      ->capture_default_str();
  cmd->add_option("--inner", c->inner,
                  "Deepest point inside the solid sampled, e.g. 0.9mm (default: the interior band "
                  "less two voxels)");
  cmd->add_option("--vdb", c->vdb, "Check this .vdb file (from sdf build) instead of building");
  cmd->add_flag("--cache", c->cache,
                "Read the grid from the level-set cache (as scenes do) or build it there");
  cmd->add_option("--threads", c->check.threads, "Threads (0: all)")
      ->check(kThreadCount)->capture_default_str();
  cmd->add_option("--repeats", c->check.repeats, "Timings per figure (the median is printed)")
      ->check(kRepeatCount)->capture_default_str();
  cmd->add_option("--seed", c->check.seed, "Random seed of the points")->capture_default_str();
  cmd->add_option("--csv", c->csv, "Also write the tables as CSV (SI units)");
  cmd->callback([s, c]() {
    const LevelSetSettings settings = settings_of(*s);
    SdfCheckOptions o = c->check;
    o.reach = parse_length_above(s->reach, "--reach", false);
    const double margin = parse_length_above(c->margin, "--margin", true);
    if (!c->inner.empty()) o.inner = -std::abs(parse_length(c->inner, "--inner"));
    const Loaded l = load_source(*s);
    std::printf("screwdem sdf check: %s, %zu triangles\n", l.what.c_str(), l.mesh.size());
    std::fflush(stdout);
    LevelSet ls = !c->vdb.empty() ? LevelSet::load(c->vdb)
                  : c->cache      ? load_or_build(l.mesh, settings, level_set_cache_dir())
                                  : LevelSet::from_mesh(l.mesh, settings);
    const LevelSetShape shape(std::move(ls));
    const MeshDistance exact(l.mesh);
    const SdfRegions regions = l.is_design && !s->whole
                                   ? screw_blade_regions(l.design, margin)
                                   : edge_regions(l.mesh, c->edge_angle, margin);
    const SdfCheckReport report = check_sdf(shape, exact, regions, o);
    print_sdf_report(report, std::cout);
    if (l.is_design && !s->whole) {
      // the mesh's own error against the design, which the level set inherits
      const BladeMeshDeviation dev = blade_mesh_deviation(l.design, l.mesh, margin);
      std::printf(
          "mesh against the design: face triangles lie %.2f um (mean), %.2f um (p99), %.2f um "
          "(max, at r = %.1f mm) from the exact helicoid faces (%zu points)\n",
          dev.mean * 1e6, dev.p99 * 1e6, dev.max * 1e6, dev.max_radius * 1e3, dev.points);
    }
    if (!c->csv.empty()) {
      write_sdf_csv(report, c->csv);
      std::printf("wrote %s\n", c->csv.c_str());
    }
  });
}

}  // namespace

void add_sdf_command(CLI::App& app) {
  auto* sdf =
      app.add_subcommand("sdf", "Level sets: build .vdb files, check them against the mesh");
  sdf->require_subcommand(1);
  add_build(*sdf);
  add_check(*sdf);
}

}  // namespace screwdem::cli
