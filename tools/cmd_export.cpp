// `screwdem export liggghts SCENE --out DIR [--bed settled.h5]`: a feeder
// scene as a LIGGGHTS-PUBLIC 3.8 input deck, for running it in a peer code.
#include <cstdio>
#include <memory>
#include <string>

#include "core/error.h"
#include "feeder/housing_surface.h"
#include "io/liggghts_export.h"
#include "io/mesh_io.h"
#include "io/scene_file.h"
#include "tools/commands.h"

namespace screwdem::cli {

void add_export_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("export", "Export a scene to another code's input");
  cmd->require_subcommand(1);
  auto* lg = cmd->add_subcommand(
      "liggghts",
      "A feeder scene as a LIGGGHTS-PUBLIC 3.8 deck: STL walls, particles, materials, motion");
  auto scene_path = std::make_shared<std::string>();
  auto o = std::make_shared<LiggghtsExportOptions>();
  o->out_dir = "liggghts-deck";
  lg->add_option("scene", *scene_path,
                 "Scene file (TOML) with a [feeder] table; omitted: the built-in scene");
  lg->add_option("-o,--out", o->out_dir,
                 "Folder for in.feeder, the STL files and bed.data (created)")
      ->capture_default_str();
  lg->add_option(
      "--bed", o->bed,
      "Start from this settled bed (settled.h5 of [output] checkpoint_at_settle, same scene); "
      "omitted: the deck pours and settles the scene's fill");
  lg->add_option(
        "--cohesion", o->cohesion,
        "auto (sjkr when the scene has cohesion), off, or sjkr (LIGGGHTS has no constant force "
        "within a gap)")
      ->capture_default_str();
  lg->add_option("--wall-thickness", o->wall_thickness,
                 "m, slab thickness of the walls (0: half the smallest radius)")
      ->check(finite_range(0.0, 1.0));
  lg->add_option("--outlet-interval", o->outlet_interval,
                 "s between deletions of particles at the outlet")
      ->check(kAboveZero)
      ->capture_default_str();
  lg->add_option("--duration", o->duration,
                 "s with the screw turning (default: the scene's [run] duration)")
      ->check(kAboveZero);
  lg->add_option(
      "--facets-per-turn", o->facets_per_turn,
      "sides of circles and screw samples per turn (default: the scene's facets_per_turn)")
      ->check(CLI::Range(8, 4096));
  lg->callback([=]() {
    const SceneSetup setup = scene_path->empty()
                                 ? read_setup_text(builtin_scene_text(), "<built-in default scene>")
                                 : read_setup_file(*scene_path);
    const LiggghtsExport r = export_liggghts(setup, *o);
    std::printf(
        "screwdem export liggghts: scene '%s', %llu particles (%s), dt = %.4g s, %llu steps "
        "turning\n",
        setup.scene.name.c_str(), static_cast<unsigned long long>(r.particles),
        r.data.empty() ? "poured by the deck" : "from the bed", r.dt,
        static_cast<unsigned long long>(r.run_steps));
    if (r.period > 0)
      std::printf("  screw: fix move/mesh rotate, axis %sx, period %.6g s\n",
                  r.axis_sign < 0 ? "-" : "+", r.period);
    for (const std::string& n : r.notes) std::printf("note: %s\n", n.c_str());
    std::printf("outputs:\n  %s\n", r.deck.c_str());
    if (!r.data.empty()) std::printf("  %s\n", r.data.c_str());
    for (const std::string& m : r.meshes) std::printf("  %s\n", m.c_str());
    std::printf("run: cd %s && liggghts -in in.feeder\n", o->out_dir.c_str());
  });

  // the built-in housing as one open surface file, for [feeder.housing]
  auto* hs = cmd->add_subcommand(
      "housing",
      "A feeder scene's built-in bin, trough and casing as one open surface mesh (STL, OBJ or "
      "PLY by extension), facing the particles: a start for [feeder.housing]");
  auto housing_scene = std::make_shared<std::string>();
  auto housing_out = std::make_shared<std::string>("housing.stl");
  auto facets = std::make_shared<int>(256);
  hs->add_option("scene", *housing_scene,
                 "Scene file (TOML) with a [feeder] table; omitted: the built-in scene");
  hs->add_option("-o,--out", *housing_out, "Mesh file to write (m)")->capture_default_str();
  hs->add_option("--facets-per-turn", *facets, "sides of the casing's circle (a multiple of 4)")
      ->check(CLI::Range(8, 4096))
      ->capture_default_str();
  hs->callback([=]() {
    const SceneSetup setup =
        housing_scene->empty() ? read_setup_text(builtin_scene_text(), "<built-in default scene>")
                               : read_setup_file(*housing_scene);
    if (!setup.feeder.present)
      throw Error("scene '" + setup.scene.name + "' has no [feeder] table: no housing to export");
    const TriangleMesh mesh = feeder_housing_surface(setup.feeder.dimensions, *facets);
    write_mesh(mesh, *housing_out, mesh_format_for(*housing_out));
    std::printf("screwdem export housing: scene '%s', %zu triangles, %zu vertices\nwrote %s\n",
                setup.scene.name.c_str(), mesh.size(), mesh.vertices.size(),
                housing_out->c_str());
  });
}

}  // namespace screwdem::cli
