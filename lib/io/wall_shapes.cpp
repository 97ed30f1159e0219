#include "io/wall_shapes.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "geometry/analytic_shapes.h"
#include "geometry/level_set.h"
#include "geometry/level_set_shape.h"
#include "geometry/mesh_check.h"
#include "io/builtin_designs.h"
#include "io/mesh_io.h"
#include "io/surface_wall.h"
#include "screws/blade_mesh.h"
#include "screws/design.h"

namespace screwdem {
namespace {

void add(WallShapes& w, std::shared_ptr<const Shape> s, const char* name) {
  w.parts.push_back(std::move(s));
  w.names.push_back(name);
}

std::string resolve(const std::string& folder, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() || folder.empty() ? path : (std::filesystem::path(folder) / p).string();
}

// level-set settings of a mesh wall: the voxel from the scene, the exterior
// band from the particles (radius + skin + range) plus room for overlap and
// the interpolation stencil
LevelSetSettings level_set_settings(TomlTable& w, const WallShapeContext& c, double fallback_voxel) {
  LevelSetSettings s;
  s.voxel_size = w.number("voxel_size", fallback_voxel, Range::between(1e-6, 0.1));
  const double overlap_room = 0.1 * c.required_reach;  // the largest overlaps stay below 5 % of R
  s.exterior_band = c.required_reach + overlap_room + 3.0 * s.voxel_size;
  s.interior_band = w.number("interior_band", 1e-3, Range::positive());
  return s;
}

std::shared_ptr<const Shape> level_set_part(const TriangleMesh& mesh, const LevelSetSettings& s,
                                            const WallShapeContext& c, const std::string& name) {
  LevelSet ls = load_or_build(mesh, s, c.cache_dir);
  return std::make_shared<LevelSetShape>(std::move(ls), name);
}

}  // namespace

std::string level_set_cache_dir() {
  if (const char* d = std::getenv("SCREWDEM_CACHE"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return std::string(d) + "/screwdem";
  if (const char* d = std::getenv("HOME"); d && *d) return std::string(d) + "/.cache/screwdem";
  return ".screwdem-cache";
}

WallShapes read_wall_shape(TomlTable& w, const WallShapeContext& context) {
  const std::string shape = w.text(
      "shape", {"plane", "box", "cylinder", "trough", "solid_cylinder", "mesh", "surface", "screw"});
  WallShapes out;
  try {
    if (shape == "plane") {
      const Vec3 point = w.vec3("point");
      const Vec3 normal = w.vec3("normal");
      add(out, std::make_shared<HalfSpace>(point, normal), "plane");
      return out;
    }
    if (shape == "box") {
      BoxContainerSpec b;
      b.lo = w.vec3("min");
      b.hi = w.vec3("max");
      b.open_top = w.boolean("open_top", true);
      if (w.has("floor_slot")) {
        TomlTable slot = w.table("floor_slot");
        const std::vector<double> x = slot.numbers("x"), y = slot.numbers("y");
        if (x.size() != 2 || y.size() != 2 || !(x[0] < x[1]) || !(y[0] < y[1]))
          slot.fail("x", "expected x = [x0, x1] and y = [y0, y1] with x0 < x1, y0 < y1 (m)");
        b.floor_hole = RectangleHole{x[0] - b.lo.x(), x[1] - b.lo.x(), y[0] - b.lo.y(), y[1] - b.lo.y()};
        slot.finish();
      }
      const auto parts = make_box_container(b);
      const char* names[] = {"floor", "side_x_min", "side_x_max", "side_y_min", "side_y_max", "lid"};
      for (std::size_t k = 0; k < parts.size(); ++k) add(out, parts[k], names[k]);
      return out;
    }
    if (shape == "mesh") {
      // a closed mesh file (a custom screw, a bin), as a level set
      const std::string file = resolve(context.folder, w.text("file"));
      MeshImportOptions o;
      const std::string units = w.text("units", "m", {"m", "mm"});
      o.scale = units == "mm" ? 1e-3 : 1.0;
      o.axis = w.text("axis", "x", {"x", "y", "z"});
      TriangleMesh mesh = read_mesh(file, o);
      const MeshReport report = check_mesh(mesh);
      if (!report.ok()) {
        std::string what = file + ": the mesh cannot become a level set:";
        for (const std::string& p : report.problems) what += "\n  " + p;
        throw Error(what);
      }
      const LevelSetSettings s = level_set_settings(w, context, 2e-4);
      add(out, level_set_part(mesh, s, context, "mesh " + file), "mesh");
      out.meshes.push_back(std::move(mesh));
      return out;
    }
    if (shape == "surface") {
      // a mesh that need not be closed, as a sheet of a thickness: exact
      // distances to its triangles, met from both sides or its front only
      SurfaceWall sw = read_surface_wall(w, context.folder, context.largest_diameter);
      add(out,
          std::make_shared<SurfaceShape>(std::move(sw.mesh), sw.thickness, sw.sides,
                                         "surface " + sw.file),
          "surface");
      return out;
    }
    if (shape == "screw") {
      // a generated screw: the blade as a level set, the shaft as an exact
      // cylinder, two parts so a sphere in their corner feels both
      const ScrewDesign design = design_by_name_or_file(w.text("design"), context.folder);
      MeshResolution res;
      res.facets_per_turn = static_cast<int>(w.integer("facets_per_turn", res.facets_per_turn, 8, 4096));
      const LevelSetSettings s = level_set_settings(w, context, 2e-4);
      ScrewMesh blade = generate_blade_mesh(design, res);
      add(out, level_set_part(blade.mesh, s, context, "blade of screw " + design.name), "blade");
      add(out,
          std::make_shared<SolidCylinder>(design.point(0, 0, design.start), design.point(0, 0, design.end()),
                                          design.shaft_radius()),
          "shaft");
      return out;  // the shaft surrounds the axis by construction: no mesh to check
    }
    const Vec3 start = w.vec3("start");
    const Vec3 end = w.vec3("end");
    const double radius = w.number("radius", Range::positive());
    if (shape == "cylinder") {
      add(out, std::make_shared<CylinderShell>(start, end, radius, Vec3::UnitZ(), M_PI), "tube");
    } else if (shape == "trough") {
      // the shell is the half opposite the opening
      const Vec3 opening = w.vec3("opening", Vec3::UnitZ());
      // the shell's arc is centred on -opening across the axis: an opening
      // along the axis (or none) leaves it no direction
      const Vec3 axis = (end - start).norm() > 0 ? Vec3((end - start).normalized()) : Vec3::Zero();
      if (!(opening.norm() > 0) ||
          !((opening - opening.dot(axis) * axis).norm() > 1e-9 * opening.norm())) {
        std::ostringstream got;
        got << "expected a direction across the trough's axis (start to end), got [" << opening.x()
            << ", " << opening.y() << ", " << opening.z() << "]";
        w.fail("opening", got.str());
      }
      const double half = w.number("half_angle", M_PI / 2, Range::between(1e-3, M_PI));
      add(out, std::make_shared<CylinderShell>(start, end, radius, Vec3(-opening), half), "trough");
    } else {
      add(out, std::make_shared<SolidCylinder>(start, end, radius), "solid");
    }
    return out;
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(w.file(), 0) == 0) throw;  // already names the scene file
    w.fail("shape", what);
  }
}

}  // namespace screwdem
